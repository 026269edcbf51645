#include "can/log_decoder.hpp"

#include <array>
#include <bitset>
#include <cstring>
#include <fstream>
#include <utility>

#include <fmt/format.h>

#include "can/protocol_catalog.hpp"
#include "firmware/parameter_validation.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "io/output_paths.hpp"

namespace slimo::can {

namespace {

namespace fw = firmware::protocol;

FrameDecoding unknown(std::string why) {
  FrameDecoding d;
  d.unknown = std::move(why);
  return d;
}

std::string_view kind_of(const CanFrame& f) {
  return f.error ? "an error frame" : f.remote ? "a remote frame" : "an extended frame";
}

std::string wrong_length(const MessageSource& m, const CanFrame& f) {
  return fmt::format("{} data bytes, {} has {}", f.length, m.name, m.length);
}

// The built-in message of a command: the two definitions' commands are disjoint (a test).
const MessageSource& builtin_message(std::uint8_t command) {
  const MessageSource* m = drive_protocol().message(command);
  return m != nullptr ? *m : *sil_bridge_protocol().message(command);
}

std::string builtin_refusal(fw::FrameStatus status, const CanFrame& f, std::uint8_t node_id) {
  switch (status) {
    case fw::FrameStatus::NotForThisNode:
      return fmt::format("the id of node {}, not of node {} (--node)", fw::node_of(f.id), node_id);
    case fw::FrameStatus::NotProtocol:
      return fmt::format("{}: the protocol has standard data frames only", kind_of(f));
    case fw::FrameStatus::UnknownCommand:
      return fmt::format("no message has command {}", fw::command_of(f.id));
    case fw::FrameStatus::WrongLength:
      return wrong_length(builtin_message(fw::command_of(f.id)), f);
    case fw::FrameStatus::OutOfRange:
      return fmt::format("{}: a value outside its range",
                         builtin_message(fw::command_of(f.id)).name);
    case fw::FrameStatus::Accepted:
      break;
  }
  return "accepted";
}

FrameDecoding builtin(const CanFrame& f, std::uint8_t node_id) {
  fw::DecodedFrame d;
  const fw::FrameStatus status = decode_bus(f, node_id, d);
  if (status != fw::FrameStatus::Accepted) {
    return unknown(builtin_refusal(status, f, node_id));
  }
  FrameDecoding out;
  out.message = &source_of(*d.message);
  for (std::uint8_t k = 0; k < d.message->signal_count; ++k) {
    const SignalSource& s = out.message->signals[k];  // in the tables' order (generated)
    out.signals.push_back({&s, d.integer(k), s.value_of(d.integer(k))});
  }
  return out;
}

bool outside_range(const SignalSource& s, double value) {
  const bool ranged = s.min != 0.0 || s.max != 0.0;
  return ranged && (value < s.min || value > s.max);
}

FrameDecoding by_dbc(const DbcDatabase& db, const CanFrame& f) {
  if (f.remote || f.error) {
    return unknown(fmt::format("{}: a DBC describes data frames only", kind_of(f)));
  }
  const DbcMessage* m = db.find(f);
  if (m == nullptr) {
    return unknown("no message of the DBC files has this id");
  }
  const MessageSource& definition = m->definition;
  if (f.length != definition.length) {
    return unknown(wrong_length(definition, f));
  }
  FrameDecoding out;
  out.message = &definition;
  const std::uint64_t word = fw::little_endian(f.data);
  for (const SignalSource& s : definition.signals) {
    const std::int64_t raw = fw::field_of(word, static_cast<std::uint8_t>(s.start),
                                          static_cast<std::uint8_t>(s.bits), s.is_signed);
    const double value = s.value_of(raw);
    if (outside_range(s, value)) {
      return unknown(fmt::format("{}: {} = {} outside [{}, {}]", definition.name, s.name, value,
                                 s.min, s.max));
    }
    out.signals.push_back({&s, raw, value});
  }
  return out;
}

const DecodedSignal* signal_named(const FrameDecoding& d, std::string_view name) {
  for (const auto& s : d.signals) {
    if (s.definition->name == name) {
      return &s;
    }
  }
  return nullptr;
}

// The index and word of a frame of `message` (index, word: ParameterValue,
// IdentificationWrite); nothing for another frame or an index beyond `words`.
std::optional<std::pair<std::size_t, std::uint32_t>> set_word(const FrameDecoding& d,
                                                              std::string_view message,
                                                              std::size_t words) {
  if (d.message == nullptr || d.message->name != message) {
    return std::nullopt;
  }
  const DecodedSignal* index = signal_named(d, "index");
  const DecodedSignal* word = signal_named(d, "word");
  if (index == nullptr || word == nullptr || index->raw < 0 ||
      index->raw >= static_cast<std::int64_t>(words)) {
    return std::nullopt;
  }
  return std::pair{static_cast<std::size_t>(index->raw), static_cast<std::uint32_t>(word->raw)};
}

// The first complete set of `Set`'s 32-bit words the log's `message` frames carry that
// `accepted` takes (its CRC and validation), or nothing.
template <class Set, class Accepted>
std::optional<Set> logged_set(const DecodedLog& log, std::string_view message,
                              const Accepted& accepted) {
  constexpr std::size_t kWords = sizeof(Set) / 4;
  std::array<std::uint32_t, kWords> words{};
  std::bitset<kWords> seen;
  for (const auto& f : log.frames) {
    const auto word = set_word(f.decoding, message, kWords);
    if (!word) {
      continue;
    }
    words[word->first] = word->second;
    seen.set(word->first);
    if (seen.all()) {
      Set set{};
      std::memcpy(&set, words.data(), sizeof(set));
      if (accepted(set)) {
        return set;
      }
    }
  }
  return std::nullopt;
}

// The built-in signal `signal` of the message named `message` (of either definition), or null.
const SignalSource* builtin_signal(std::string_view message, std::string_view signal) {
  for (const ProtocolSource* p : {&drive_protocol(), &sil_bridge_protocol()}) {
    for (const MessageSource& m : p->messages) {
      if (m.name == message) {
        return m.signal(signal);
      }
    }
  }
  return nullptr;
}

}  // namespace

bool whole_number(const DecodedSignal& s) {
  return s.definition->scale == 1.0 && s.definition->offset == 0.0;
}

std::string number_text(const DecodedSignal& s) {
  return whole_number(s) ? fmt::format("{}", s.raw) : fmt::format("{}", s.value);
}

std::string value_text(const DecodedSignal& s) {
  std::string text = number_text(s);
  if (!s.definition->unit.empty()) {
    text += " " + s.definition->unit;
  }
  if (const std::string* name = s.definition->value_name(s.raw)) {
    text += fmt::format(" ({})", *name);
  }
  return text;
}

FrameDecoder builtin_decoder(std::uint8_t node_id) {
  return [node_id](const CanFrame& f) { return builtin(f, node_id); };
}

FrameDecoder dbc_decoder(const DbcDatabase& db) {
  return [&db](const CanFrame& f) { return by_dbc(db, f); };
}

DecodedLog decode_log(std::istream& in, const std::string& source, const FrameDecoder& decode) {
  CandumpReader reader(in, source, Strictness::lenient);
  DecodedLog log;
  reader.on_rejection([&log](std::size_t line, const LineError& e) {
    if (log.first_rejected.size() < kListedRejections) {
      log.first_rejected.push_back({line, e});
    }
  });
  while (auto f = reader.next()) {
    FrameDecoding d = decode(f->frame);
    ++(d.message != nullptr ? log.decoded : log.unknown);
    log.frames.push_back({std::move(*f), reader.line(), std::move(d)});
  }
  log.lines = reader.lines_read();
  log.rejected = reader.rejections();
  return log;
}

DecodedLog decode_log_file(const std::filesystem::path& path, const FrameDecoder& decode) {
  io::check_input_file(path);
  std::ifstream in(path);
  if (!in) {
    throw CandumpError(path.string(), "cannot read");
  }
  return decode_log(in, path.string(), decode);
}

std::optional<firmware::ParameterSet> logged_parameters(const DecodedLog& log) {
  return logged_set<firmware::ParameterSet>(
      log, "ParameterValue",
      [](const firmware::ParameterSet& p) { return firmware::validate(p).ok(); });
}

std::optional<firmware::IdentificationSet> logged_identification_set(const DecodedLog& log) {
  return logged_set<firmware::IdentificationSet>(
      log, "IdentificationWrite", [](const firmware::IdentificationSet& s) {
        return s.magic == firmware::kIdentificationMagic && firmware::compute_crc(s) == s.crc;
      });
}

SignalQuantity quantity_of(const MessageSource& m, const SignalSource& s) {
  if (s.quantity != SignalQuantity::none) {
    return s.quantity;
  }
  const SignalSource* builtin = builtin_signal(m.name, s.name);
  return builtin != nullptr && builtin->unit == s.unit ? builtin->quantity : SignalQuantity::none;
}

const std::optional<SiConversion::Converted>& SiConversion::converted(const MessageSource& m,
                                                                      const SignalSource& s) {
  const auto known = converted_.find(&s);
  if (known != converted_.end()) {
    return known->second;
  }
  std::optional<Converted>& c = converted_[&s];
  if (const SignalQuantity q = quantity_of(m, s); q != SignalQuantity::none) {
    const SiSignal si = si_of_(s, q);
    c = Converted{s, si.per_unit};
    c->definition.name = si.name;
    c->definition.unit = si.unit;
    c->definition.scale *= si.per_unit;
    c->definition.offset *= si.per_unit;
    c->definition.min *= si.per_unit;
    c->definition.max *= si.per_unit;
  }
  return c;
}

void SiConversion::convert(DecodedLog& log) {
  for (auto& f : log.frames) {
    for (auto& s : f.decoding.signals) {
      if (const auto& c = converted(*f.decoding.message, *s.definition)) {
        s.definition = &c->definition;
        s.value *= c->per_unit;
      }
    }
  }
}

}  // namespace slimo::can
