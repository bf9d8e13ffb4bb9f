#pragma once
// Facts about the machine that results are named with.
#include <string>

namespace mcvo {

// /proc/cpuinfo's "model name" ("unknown" where there is none): speeds are named with it.
std::string cpu_model_name();

}  // namespace mcvo
