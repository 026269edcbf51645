// slimo-protocol-gen DEFINITION TABLES DBC MARKDOWN: reads a protocol definition once and
// writes, in one run, the firmware's codec tables, the DBC (node 1) and the Markdown
// reference. A file whose text is already right is left alone, so that regenerating does not
// rebuild what includes the tables.
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "can/dbc_writer.hpp"
#include "can/protocol_reference.hpp"
#include "can/protocol_source.hpp"
#include "io/output_file.hpp"

namespace {

// Only a regular file of the text's size is read back: a device (/dev/full reads zeros
// without end) or a file of another size is written at once.
bool holds(const std::filesystem::path& path, const std::string& text) {
  std::error_code ignored;
  if (!std::filesystem::is_regular_file(path, ignored) ||
      std::filesystem::file_size(path, ignored) != text.size()) {
    return false;
  }
  std::ostringstream old;
  old << std::ifstream(path, std::ios::binary).rdbuf();
  return old.str() == text;
}

void write_if_changed(const std::filesystem::path& path, const std::string& text) {
  if (holds(path, text)) {
    return;
  }
  slimo::io::write_file(path, text, slimo::io::OutputFile::Mode::Binary);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: slimo-protocol-gen DEFINITION.toml TABLES.hpp DBC MARKDOWN.md\n";
    return 2;
  }
  try {
    const slimo::can::ProtocolSource p = slimo::can::read_protocol(argv[1]);
    write_if_changed(argv[2], slimo::can::generate_tables_header(p));
    write_if_changed(argv[3], slimo::can::dbc_text(p, 1));
    write_if_changed(argv[4], slimo::can::markdown_reference(p, 1));
  } catch (const std::exception& e) {
    std::cerr << "slimo-protocol-gen: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
