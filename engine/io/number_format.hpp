#pragma once

#include <string>

namespace hps::io {

// The shortest decimal text that reads back as the same double (std::to_chars),
// "nan" and "inf"/"-inf" otherwise: machine outputs are exact and
// byte-identical whenever the numbers are.
std::string format_number(double value);

}  // namespace hps::io
