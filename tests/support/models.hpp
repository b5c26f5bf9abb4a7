#pragma once
// The shipped robot models the tests load (absolute paths into the checkout), and a heading for
// their closed-loop runs.
#include <string>

namespace pinnpc::test_support {

inline const std::string kKirinModel = std::string(PINNPC_SOURCE_DIR) + "/models/kirin/kirin.xml";

// rad: a yaw far from 0, so that a mix-up of world and torso axes shows.
inline constexpr double kTestYaw = 2.95;

}  // namespace pinnpc::test_support
