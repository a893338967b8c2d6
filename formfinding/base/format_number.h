#pragma once
// Numbers in messages and reports, locale-independent.
//   formatNumber(v, 6)  -> "%.6g"-style text with `significant` digits ("1.5", "2e-07", "inf").
//   exactNumber(v)      -> the shortest text that reads back as exactly v ("7.333333333333333e+82"):
//                          for a value read from a file that is out of range, so the message shows the
//                          value as it is, with no conversion to an integer type (which would be
//                          undefined behaviour beyond that type's range).
#include <string>

namespace ff {

std::string formatNumber(double v, int significant = 6);
std::string exactNumber(double v);

}  // namespace ff
