// The folders of the sources that tests read (the protocol definitions and their generated
// DBCs), from SLIMO_SOURCE_DIR, which every test target defines.
#pragma once

#include <filesystem>

namespace slimo::testing {

inline const std::filesystem::path kProtocolDir =
    std::filesystem::path(SLIMO_SOURCE_DIR) / "firmware/protocol";

}  // namespace slimo::testing
