// The largest single allocation made while a probe is active, through a replaced global
// operator new (linked only into the test that needs it): proves a forged count allocates nothing big.
#pragma once

#include <cstddef>

namespace sfx_codec_test {

void start_allocation_probe();
// The largest request since start_allocation_probe(), in bytes; stops the probe.
std::size_t stop_allocation_probe();

}  // namespace sfx_codec_test
