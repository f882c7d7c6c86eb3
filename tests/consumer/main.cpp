// Uses rockdem through its umbrella header only, as a user's program would.
#include "rockdem/rockdem.hpp"

int main() { return rockdem::perp(rockdem::vec2(1.0, 0.0)) == rockdem::vec2(0.0, 1.0) ? 0 : 1; }
