#pragma once
// Numbers as text and files as text: the formats the messages, reports and files print, each
// written once. None of them depends on the locale beyond the C one the program runs in.
#include <filesystem>
#include <string>

namespace pinnpc {

// v as printf's "%.<digits>g" prints it, which is also std::ostream's default notation at
// precision `digits`: at most `digits` significant digits, trailing zeros dropped, the
// exponent form for exponents below -4 or from `digits` on (1e-05, 1.5e+06 at 6); "nan",
// "-nan", "inf", "-inf" for the non-finite values. digits in [1, 17].
std::string format_general(double v, int digits);
// v as printf's "%.<decimals>f" prints it (always `decimals` digits after the point).
std::string format_fixed(double v, int decimals);
// v with the fewest significant digits (1 to 17) of "%.*g" that read back as v, in %g's
// notation (230 is "2.3e+02"; format_value prints it "230"); a non-finite v as "%.17g" prints it.
std::string format_shortest(double v);

// The whole content of the file at p, byte for byte; empty if it cannot be opened.
std::string read_text(const std::filesystem::path& p);

}  // namespace pinnpc
