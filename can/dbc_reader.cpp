#include "can/dbc_reader.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <optional>

#include <fmt/format.h>

#include "io/output_paths.hpp"

namespace slimo::can {

namespace {

namespace fw = firmware::protocol;

constexpr std::uint32_t kExtendedBit = 0x80000000U;  // a BO_ id with bit 31: an extended frame

using std::string_view_literals::operator""sv;

// Statements that change no decoded value, skipped up to their ';'.
constexpr std::array kSkippedStatements{"CM_"sv,        "BA_DEF_"sv,      "BA_DEF_DEF_"sv,
                                        "BA_"sv,        "BA_DEF_REL_"sv,  "BA_DEF_DEF_REL_"sv,
                                        "BA_REL_"sv,    "VAL_TABLE_"sv,   "BO_TX_BU_"sv,
                                        "EV_"sv,        "ENVVAR_DATA_"sv, "SIG_GROUP_"sv,
                                        "SGTYPE_"sv,    "SGTYPE_VAL_"sv,  "SIG_TYPE_REF_"sv,
                                        "BU_SG_REL_"sv, "BU_EV_REL_"sv,   "BU_BO_REL_"sv,
                                        "CAT_DEF_"sv,   "CAT_"sv};
// Statements of one line that change no decoded value.
constexpr std::array kSkippedLines{"VERSION"sv, "BS_"sv, "BU_"sv};

bool has_id(const DbcMessage& m, std::uint32_t id, bool extended) {
  return m.id == id && m.extended == extended;
}

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

bool is_word_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

template <std::size_t N>
bool one_of(const std::array<std::string_view, N>& names, std::string_view name) {
  return std::ranges::find(names, name) != names.end();
}

// The first word of a line: what kind of statement it begins ("BO_", "SG_", "CM_", ...).
std::string_view keyword_of(std::string_view line) {
  const auto start = line.find_first_not_of(" \t");
  if (start == std::string_view::npos) {
    return {};
  }
  const auto end = line.find_first_of(" \t:", start);
  return line.substr(start, end == std::string_view::npos ? end : end - start);
}

// A cursor on the text of one statement, which fails at its line.
class Cursor {
 public:
  Cursor(std::string_view text, const std::string& source, std::size_t line)
      : text_(text), source_(source), line_(line) {}

  [[noreturn]] void fail(std::string_view reason) const { throw DbcError(source_, line_, reason); }

  bool at_end() {
    skip_blanks();
    return text_.empty();
  }

  bool eat(char c) {
    skip_blanks();
    if (text_.empty() || text_.front() != c) {
      return false;
    }
    text_.remove_prefix(1);
    return true;
  }

  void expect(char c, std::string_view form) {
    if (!eat(c)) {
      fail(fmt::format("expected '{}' in {}", c, form));
    }
  }

  // The next character, blanks included (the byte order and sign of "@1+").
  char next_char(std::string_view form) {
    if (text_.empty()) {
      fail(fmt::format("{} ends early", form));
    }
    const char c = text_.front();
    text_.remove_prefix(1);
    return c;
  }

  std::string_view word(std::string_view what) {
    skip_blanks();
    const auto end = std::ranges::find_if_not(text_, is_word_char) - text_.begin();
    if (end == 0) {
      fail(fmt::format("expected {}", what));
    }
    return take(static_cast<std::size_t>(end));
  }

  // The text up to the next blank or `stop`, for a number.
  std::string_view token(std::string_view stop) {
    skip_blanks();
    const auto end = text_.find_first_of(std::string(stop) + " \t");
    return take(end == std::string_view::npos ? text_.size() : end);
  }

  std::string quoted(std::string_view what) {
    skip_blanks();
    const auto close =
        text_.size() > 1 && text_.front() == '"' ? text_.find('"', 1) : std::string_view::npos;
    if (close == std::string_view::npos) {
      fail(fmt::format("expected {} in double quotes", what));
    }
    std::string inside(text_.substr(1, close - 1));
    text_.remove_prefix(close + 1);
    return inside;
  }

  template <typename T>
  T whole(std::string_view text, std::string_view what) const {
    T value{};
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) {
      fail(fmt::format("{} '{}' is not a whole number in range", what, text));
    }
    return value;
  }

  double number(std::string_view text, std::string_view what) const {
    const std::string_view digits = text.starts_with('+') ? text.substr(1) : text;
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size() ||
        !std::isfinite(value)) {
      fail(fmt::format("{} '{}' is not a finite number", what, text));
    }
    return value;
  }

 private:
  void skip_blanks() {
    while (!text_.empty() && is_blank(text_.front())) {
      text_.remove_prefix(1);
    }
  }

  std::string_view take(std::size_t n) {
    const std::string_view taken = text_.substr(0, n);
    text_.remove_prefix(n);
    return taken;
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t line_;
};

// The lines of a text, without their '\n' or "\r\n".
std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> lines;
  while (!text.empty()) {
    const auto end = text.find('\n');
    std::string_view line = text.substr(0, end);
    if (line.ends_with('\r')) {
      line.remove_suffix(1);
    }
    lines.push_back(line);
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
  }
  return lines;
}

class Reader {
 public:
  Reader(std::string_view text, const std::string& source, DbcDatabase& db)
      : lines_(lines_of(text)), source_(source), db_(db) {}

  void read() {
    const std::size_t before = db_.messages.size();
    for (next_ = 0; next_ < lines_.size();) {
      statement();
    }
    if (db_.messages.size() == before) {
      throw DbcError(source_, lines_.size(), "no message (BO_) in the file");
    }
  }

 private:
  std::size_t line_number() const { return next_ + 1; }
  Cursor cursor(std::string_view text) const { return {text, source_, line_number()}; }
  Cursor cursor(std::string_view text, std::size_t line) const { return {text, source_, line}; }

  void statement() {
    const std::string_view line = lines_[next_];
    const std::string_view keyword = keyword_of(line);
    if (keyword == "SG_") {
      signal(line);
    } else {
      current_ = std::nullopt;  // a message's signals follow its BO_ line
      if (keyword == "BO_") {
        message(line);
      } else if (keyword == "VAL_") {
        const std::size_t first = line_number();
        value_table(until_semicolon(), first);
      } else if (keyword == "NS_") {
        skip_indented_block();
        return;
      } else if (one_of(kSkippedStatements, keyword)) {
        (void)until_semicolon();
      } else if (!keyword.empty() && !one_of(kSkippedLines, keyword)) {
        refuse(keyword);
      }
    }
    ++next_;
  }

  [[noreturn]] void refuse(std::string_view keyword) const {
    const Cursor at = cursor(lines_[next_]);
    if (keyword == "SIG_VALTYPE_") {
      at.fail("SIG_VALTYPE_: float signals are not supported (integer signals only)");
    }
    if (keyword == "SG_MUL_VAL_") {
      at.fail("SG_MUL_VAL_: multiplexed signals are not supported");
    }
    at.fail(fmt::format("unknown statement '{}'", keyword));
  }

  // NS_ : and the indented symbol names under it.
  void skip_indented_block() {
    ++next_;
    while (next_ < lines_.size() && !lines_[next_].empty() && is_blank(lines_[next_].front())) {
      ++next_;
    }
  }

  // The statement from the current line to its ';' outside quotes, the lines it spans joined
  // (a CM_ string may hold newlines and semicolons); next_ is left on its last line.
  std::string until_semicolon() {
    const std::size_t first = next_;
    std::string text;
    bool in_quotes = false;
    for (; next_ < lines_.size(); ++next_) {
      for (const char c : lines_[next_]) {
        text += c;
        if (c == '"') {
          in_quotes = !in_quotes;
        } else if (c == ';' && !in_quotes) {
          return text;
        }
      }
      text += ' ';
    }
    throw DbcError(source_, first + 1,
                   fmt::format("{} is not closed with ';'", keyword_of(lines_[first])));
  }

  void message(std::string_view line) {
    static constexpr std::string_view kForm = "BO_ ID NAME: LENGTH SENDER";
    Cursor c = cursor(line);
    (void)c.word("BO_");
    const auto raw_id = c.whole<std::uint32_t>(c.word("the id"), "the id");
    DbcMessage m;
    m.extended = (raw_id & kExtendedBit) != 0;
    m.id = raw_id & ~kExtendedBit;
    if (m.id > (m.extended ? fw::kExtendedIdMask : fw::kStandardIdMask)) {
      c.fail(fmt::format("id {} is beyond {}", raw_id,
                         m.extended ? "a 29-bit extended id"
                                    : "an 11-bit standard id (bit 31 set marks an extended one)"));
    }
    m.definition.name = c.word("the message name");
    c.expect(':', kForm);
    m.definition.length = c.whole<std::uint8_t>(c.word("the length"), "the length");
    if (m.definition.length > fw::kMaxDataLength) {
      c.fail(fmt::format("{} data bytes: CAN FD is not supported (classic CAN: at most 8)",
                         m.definition.length));
    }
    m.definition.sender = c.word("the sender");
    if (!c.at_end()) {
      c.fail(fmt::format("unexpected text after {}", kForm));
    }
    m.source = fmt::format("{}:{}", source_, line_number());
    if (const DbcMessage* other = message_of(raw_id)) {
      c.fail(fmt::format("BO_ {} {} has the id of {} at {}", raw_id, m.definition.name,
                         other->definition.name, other->source));
    }
    db_.messages.push_back(std::move(m));
    current_ = db_.messages.size() - 1;
  }

  void signal(std::string_view line) {
    Cursor c = cursor(line);
    if (!current_) {
      c.fail("SG_ outside a message: a signal follows its BO_ line");
    }
    MessageSource& m = db_.messages[*current_].definition;
    SignalSource s = signal_fields(c);
    if (s.start + s.bits > 8 * m.length) {
      c.fail(fmt::format("{}: bits {} to {} are outside the {} bytes of {}", s.name, s.start,
                         s.start + s.bits - 1, m.length, m.name));
    }
    if (m.signal(s.name) != nullptr) {
      c.fail(fmt::format("{}: a second signal of that name in {}", s.name, m.name));
    }
    m.signals.push_back(std::move(s));
  }

  // NAME : START|LENGTH@1+ (FACTOR,OFFSET) [MIN|MAX] "UNIT" RECEIVERS
  static SignalSource signal_fields(Cursor& c) {
    static constexpr std::string_view kForm =
        "SG_ NAME : START|LENGTH@1+ (FACTOR,OFFSET) [MIN|MAX] \"UNIT\" RECEIVERS";
    (void)c.word("SG_");
    SignalSource s;
    s.name = c.word("the signal name");
    if (!c.eat(':')) {
      c.fail(fmt::format("{}: multiplexed signals (M, mN) are not supported", s.name));
    }
    s.start = c.whole<std::uint8_t>(c.token("|"), "the start bit");
    c.expect('|', kForm);
    s.bits = c.whole<std::uint8_t>(c.token("@"), "the length");
    c.expect('@', kForm);
    const char order = c.next_char(kForm);
    const char sign = c.next_char(kForm);
    byte_order_and_sign(c, s, order, sign);
    c.expect('(', kForm);
    s.scale = c.number(c.token(","), "the factor");
    if (s.scale == 0.0) {
      c.fail(fmt::format("{}: the factor is 0", s.name));
    }
    c.expect(',', kForm);
    s.offset = c.number(c.token(")"), "the offset");
    c.expect(')', kForm);
    c.expect('[', kForm);
    s.min = c.number(c.token("|"), "the minimum");
    c.expect('|', kForm);
    s.max = c.number(c.token("]"), "the maximum");
    c.expect(']', kForm);
    s.unit = c.quoted("the unit");
    while (!c.at_end()) {  // the receivers: names, comma-separated
      (void)c.eat(',');
      (void)c.word("a receiver");
    }
    return s;
  }

  static void byte_order_and_sign(const Cursor& c, SignalSource& s, char order, char sign) {
    if (order == '0') {
      c.fail(fmt::format("{}: big-endian (@0) signals are not supported (little-endian @1 only)",
                         s.name));
    }
    if (order != '1' || (sign != '+' && sign != '-')) {
      c.fail(fmt::format("{}: expected @1+ or @1-, got @{}{}", s.name, order, sign));
    }
    s.is_signed = sign == '-';
    if (s.bits < 1 || s.bits > 64 || (!s.is_signed && s.bits == 64)) {
      c.fail(fmt::format("{}: {} bits: a signal has 1 to 64 (unsigned: 63)", s.name, s.bits));
    }
  }

  // VAL_ ID SIGNAL VALUE "NAME" ... ;
  void value_table(const std::string& text, std::size_t line) {
    Cursor c = cursor(text, line);
    (void)c.word("VAL_");
    const auto raw_id = c.whole<std::uint32_t>(c.word("the id"), "the id");
    const std::string_view name = c.word("the signal name");
    SignalSource* s = signal_of(raw_id, name);
    if (s == nullptr) {
      c.fail(fmt::format("VAL_ {} {}: no such signal in the messages above", raw_id, name));
    }
    s->values.clear();
    while (!c.eat(';')) {
      const auto value = c.whole<std::int64_t>(c.token(" "), "the value");
      s->values.emplace_back(value, c.quoted("the value's name"));
    }
    if (!c.at_end()) {
      c.fail("unexpected text after the ';' of VAL_");
    }
  }

  // The message of a DBC id (bit 31: extended) read so far, or null.
  DbcMessage* message_of(std::uint32_t raw_id) {
    const auto it = std::ranges::find_if(db_.messages, [&](const auto& m) {
      return has_id(m, raw_id & ~kExtendedBit, (raw_id & kExtendedBit) != 0);
    });
    return it == db_.messages.end() ? nullptr : &*it;
  }

  SignalSource* signal_of(std::uint32_t raw_id, std::string_view name) {
    DbcMessage* m = message_of(raw_id);
    if (m == nullptr) {
      return nullptr;
    }
    const auto it = std::ranges::find(m->definition.signals, name, &SignalSource::name);
    return it == m->definition.signals.end() ? nullptr : &*it;
  }

  std::vector<std::string_view> lines_;
  const std::string& source_;
  DbcDatabase& db_;
  std::size_t next_ = 0;                // the line being read (0-based)
  std::optional<std::size_t> current_;  // the message whose SG_ lines are being read
};

}  // namespace

DbcError::DbcError(const std::string& source, std::size_t line, std::string_view reason)
    : std::runtime_error(fmt::format("{}:{}: {}", source, line, reason)) {}

const DbcMessage* DbcDatabase::find(const fw::CanFrame& f) const {
  if (f.remote || f.error) {
    return nullptr;
  }
  const auto it =
      std::ranges::find_if(messages, [&](const auto& m) { return has_id(m, f.id, f.extended); });
  return it == messages.end() ? nullptr : &*it;
}

void read_dbc_text(std::string_view text, const std::string& source, DbcDatabase& db) {
  Reader(text, source, db).read();
}

DbcDatabase read_dbc_files(const std::vector<std::filesystem::path>& files) {
  DbcDatabase db;
  for (const auto& file : files) {
    io::check_input_file(file);
    std::ifstream in(file, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) {
      throw std::runtime_error(fmt::format("{}: cannot read", file.string()));
    }
    read_dbc_text(text, file.string(), db);
  }
  return db;
}

}  // namespace slimo::can
