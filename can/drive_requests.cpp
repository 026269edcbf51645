#include "can/drive_requests.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "can/protocol_catalog.hpp"
#include "firmware/drive_can_node.hpp"
#include "firmware/parameter_validation.hpp"

namespace slimo::can {

namespace {
namespace fw = firmware::protocol;

const std::string& name_of(fw::Command c) {
  return source_of(*fw::message_of(c)).name;
}

// The name the definition gives a status message's result value, or the number.
std::string result_name(fw::Command status, std::int64_t result) {
  const SignalSource* s = drive_protocol().message(static_cast<int>(status))->signal("result");
  for (const auto& [value, name] : s->values) {
    if (value == result) {
      return name;
    }
  }
  return std::to_string(result);
}

// Sends ParameterRead(index) until its ParameterValue comes; throws after `attempts`.
std::uint32_t read_parameter_word(CanBus& bus, const RequestSettings& s, std::uint8_t index,
                                  int attempts, std::int64_t time_us,
                                  const std::function<void()>& pump) {
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const auto value = ask(bus, s, fw::Command::ParameterRead, RawSignals{index},
                           fw::Command::ParameterValue, time_us, pump, [index](const auto& d) {
                             return d.integer(fw::signal::ParameterValue::index) == index;
                           });
    if (value) {
      return static_cast<std::uint32_t>(value->integer(fw::signal::ParameterValue::word));
    }
  }
  throw std::runtime_error(fmt::format(
      "no answer from controller node {} on the bus (parameter word {}): is it running?", s.node_id,
      index));
}

// The printed name of a status' field code: a parameter's or an identification set's.
std::string field_name(fw::Command status, std::int64_t field) {
  const auto code = static_cast<std::uint8_t>(field);
  const std::string_view name =
      status == fw::Command::IdentificationStatus
          ? slimo::name_of(static_cast<firmware::IdentificationField>(code))
          : slimo::name_of(static_cast<firmware::ParameterField>(code));
  return name.empty() ? std::to_string(field) : fmt::format("{} ({})", name, field);
}

// Sends c and waits for the status it causes (ParameterStatus or IdentificationStatus, whose
// result 0 is Accepted and whose second signal the field refused); throws unless Accepted.
void expect_accepted(CanBus& bus, const RequestSettings& settings, fw::Command c,
                     const RawSignals& raw, const std::function<void()>& pump,
                     fw::Command status_command = fw::Command::ParameterStatus) {
  static_assert(fw::signal::ParameterStatus::result == fw::signal::IdentificationStatus::result &&
                fw::signal::ParameterStatus::field == fw::signal::IdentificationStatus::field);
  const auto status = ask(bus, settings, c, raw, status_command, 0, pump);
  if (!status) {
    throw std::runtime_error(
        fmt::format("controller node {} did not answer {}", settings.node_id, name_of(c)));
  }
  const auto result = status->integer(fw::signal::ParameterStatus::result);
  if (result == 0) {
    return;
  }
  throw std::runtime_error(
      fmt::format("controller node {} refused {}: {} (field {})", settings.node_id, name_of(c),
                  result_name(status_command, result),
                  field_name(status_command, status->integer(fw::signal::ParameterStatus::field))));
}

}  // namespace

void send_message(CanBus& bus, std::uint8_t node_id, const fw::MessageDefinition& m,
                  const RawSignals& raw, std::int64_t time_us) {
  BusFrame f{time_us, {}};
  if (!fw::encode_raw(&m, node_id, raw, f.frame)) {
    throw std::runtime_error(
        fmt::format("a value of {} is outside its range on the bus", source_of(m).name));
  }
  bus.send(f);
}

std::optional<fw::DecodedFrame> ask(CanBus& bus, const RequestSettings& settings, fw::Command c,
                                    const RawSignals& raw, fw::Command answer, std::int64_t time_us,
                                    const std::function<void()>& pump,
                                    const std::function<bool(const fw::DecodedFrame&)>& wanted) {
  send_request(bus, settings.node_id, c, raw, time_us);
  if (pump) {
    pump();
  }
  BusFrame f;
  while (bus.receive(f, settings.timeout)) {
    fw::DecodedFrame d;
    if (fw::decode(f.frame, settings.node_id, d) == fw::FrameStatus::Accepted &&
        d.message->command == static_cast<std::uint8_t>(answer) && (!wanted || wanted(d))) {
      return d;
    }
  }
  return std::nullopt;
}

void await_controller(CanBus& bus, const RequestSettings& settings) {
  (void)read_parameter_word(bus, settings, 0, settings.startup_attempts, 0, {});
}

firmware::ParameterSet read_parameters(CanBus& bus, const RequestSettings& settings,
                                       std::int64_t time_us, const std::function<void()>& pump) {
  std::array<std::uint32_t, firmware::kParameterWords> words{};
  for (std::uint8_t k = 0; k < firmware::kParameterWords; ++k) {
    words[k] = read_parameter_word(bus, settings, k, settings.attempts, time_us, pump);
  }
  firmware::ParameterSet running{};
  std::memcpy(&running, words.data(), sizeof(running));
  return running;
}

void download_parameters(CanBus& bus, const RequestSettings& settings,
                         const firmware::ParameterSet& set, const std::function<void()>& pump) {
  std::array<std::uint32_t, firmware::kParameterWords> words{};
  std::memcpy(words.data(), &set, sizeof(set));
  expect_accepted(bus, settings, fw::Command::ParameterUnlock,
                  RawSignals{firmware::kParameterUnlockKey}, pump);
  for (std::uint8_t k = 0; k < firmware::kParameterWords; ++k) {
    expect_accepted(bus, settings, fw::Command::ParameterWrite, RawSignals{k, words[k]}, pump);
  }
  expect_accepted(bus, settings, fw::Command::ParameterCommit, RawSignals{set.crc}, pump);
}

void start_identification(CanBus& bus, const RequestSettings& settings,
                          const firmware::IdentificationSet& set,
                          const std::function<void()>& pump) {
  std::array<std::uint32_t, firmware::kIdentificationWords> words{};
  std::memcpy(words.data(), &set, sizeof(set));
  for (std::uint8_t k = 0; k < firmware::kIdentificationWords; ++k) {
    expect_accepted(bus, settings, fw::Command::IdentificationWrite, RawSignals{k, words[k]}, pump,
                    fw::Command::IdentificationStatus);
  }
  expect_accepted(bus, settings, fw::Command::IdentificationStart, RawSignals{set.crc}, pump,
                  fw::Command::IdentificationStatus);
}

}  // namespace slimo::can
