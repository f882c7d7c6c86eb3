// Second translation unit of static.all_headers (see all_headers.cpp).
#include <rockdem/rockdem.hpp>

namespace rockdem_test {
rockdem::vec2 perp_in_second_translation_unit(const rockdem::vec2& v) { return rockdem::perp(v); }
}  // namespace rockdem_test
