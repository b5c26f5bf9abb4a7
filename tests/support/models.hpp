#pragma once
// The shipped robot models the tests load (absolute paths into the checkout).
#include <string>

namespace pinnpc::test_support {

inline const std::string kKirinModel = std::string(PINNPC_SOURCE_DIR) + "/models/kirin/kirin.xml";

}  // namespace pinnpc::test_support
