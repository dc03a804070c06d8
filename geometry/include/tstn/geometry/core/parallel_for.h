// Splits independent work over the machine's cores: the closest-point queries of fitting, which
// are many, short and read-only. std::thread only; a range too small to pay for threads runs inline.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace tstn::geometry {

// Calls body(begin, end) on disjoint ranges covering [0, n). `grain` is the smallest range worth a
// thread. body must not throw.
template <typename Body>
void parallel_for(std::ptrdiff_t n, Body&& body, std::ptrdiff_t grain = 1024) {
  const std::ptrdiff_t cores = std::max(1u, std::thread::hardware_concurrency());
  const std::ptrdiff_t parts = std::max<std::ptrdiff_t>(1, std::min(cores, n / std::max<std::ptrdiff_t>(1, grain)));
  if (parts <= 1) {
    if (n > 0) body(std::ptrdiff_t{0}, n);
    return;
  }
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(parts - 1));
  for (std::ptrdiff_t p = 1; p < parts; ++p) threads.emplace_back([&body, n, parts, p] { body(n * p / parts, n * (p + 1) / parts); });
  body(0, n / parts);
  for (std::thread& t : threads) t.join();
}

}  // namespace tstn::geometry
