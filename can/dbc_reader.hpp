// A strict reader of the DBC files slimo writes (can/dbc_writer) and of others of the same
// kind, for decoding a log with them instead of the built-in definitions (`slimo decode
// --dbc`). It reads what decoding needs and nothing less:
//
//   BO_ ID NAME: LENGTH SENDER
//    SG_ NAME : START|LENGTH@1+ (FACTOR,OFFSET) [MIN|MAX] "UNIT" RECEIVERS
//   VAL_ ID SIGNAL VALUE "NAME" ... ;
//
// and skips the statements that do not change a decoded value (VERSION, NS_, BS_, BU_, CM_,
// BA_DEF_, BA_, ...). What it cannot decode exactly is refused at its line rather than
// decoded wrongly: big-endian (@0) and multiplexed signals, float signals (SIG_VALTYPE_),
// CAN FD lengths, a field outside its frame, an unknown statement.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "can/protocol_source.hpp"
#include "firmware/protocol/can_frame.hpp"

namespace slimo::can {

// A line the reader cannot read: what() is "FILE:LINE: reason".
class DbcError : public std::runtime_error {
 public:
  DbcError(const std::string& source, std::size_t line, std::string_view reason);
};

// One BO_ with its signals. The definition's command is 0: a DBC names frames by id.
struct DbcMessage {
  std::uint32_t id = 0;   // without the extended flag
  bool extended = false;  // the BO_ id had bit 31 set
  MessageSource definition;
  std::string source;  // "FILE:LINE" of its BO_, for a second definition of the id
};

// The messages of one or more DBC files.
struct DbcDatabase {
  std::vector<DbcMessage> messages;
  // The message of f's id and format, or null; remote and error frames have none.
  [[nodiscard]] const DbcMessage* find(const firmware::protocol::CanFrame& f) const;
};

// Adds the messages of a DBC text to db; `source` names it in errors. An id db already has
// is refused (two files that define one frame would decode it by whichever came first).
void read_dbc_text(std::string_view text, const std::string& source, DbcDatabase& db);

// The messages of the files, in order; throws DbcError, or std::invalid_argument for a file
// that is missing or a folder.
[[nodiscard]] DbcDatabase read_dbc_files(const std::vector<std::filesystem::path>& files);

}  // namespace slimo::can
