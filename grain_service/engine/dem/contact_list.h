// Candidate contacts of one kind (disc-disc, disc-wall or disc-fixed disc) as
// a structure of arrays, sorted by key (first << 32 | second): the force loop
// then runs in a fixed order, and the per-contact history (tangential spring,
// rolling spring) carries over a rebuild by one linear merge of the keys.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace cosim::grain::dem {

constexpr uint64_t contact_key(int32_t first, int32_t second) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(first)) << 32) |
         static_cast<uint32_t>(second);
}

struct ContactList {
  std::vector<uint64_t> key;
  std::vector<int32_t> first, second;      // first: a disc; second: a disc, wall or fixed disc
  std::vector<double> xi;                  // tangential spring elongation, m
  std::vector<double> roll;                // rolling-spring torque (EPSD), N
  std::vector<double> dashpot;             // normal damping constant c
  std::vector<double> normal, tangential;  // last forces, N/m

  std::size_t size() const { return key.size(); }

  // Replaces the candidates by `keys` (sorted), keeping xi and roll of the
  // keys present before; dashpot(first, second) gives a candidate's damping
  // constant.
  template <class Dashpot>
  void adopt(std::vector<uint64_t> keys, Dashpot&& dashpot_of) {
    const std::vector<uint64_t> old_key = std::exchange(key, std::move(keys));
    const std::vector<double> old_xi = std::exchange(xi, {});
    const std::vector<double> old_roll = std::exchange(roll, {});
    const std::size_t n = key.size();
    xi.assign(n, 0.0);
    roll.assign(n, 0.0);
    first.resize(n);
    second.resize(n);
    dashpot.resize(n);
    normal.assign(n, 0.0);
    tangential.assign(n, 0.0);
    for (std::size_t p = 0, q = 0; p < n; ++p) {
      first[p] = static_cast<int32_t>(key[p] >> 32);
      second[p] = static_cast<int32_t>(key[p] & 0xffffffffu);
      dashpot[p] =
          dashpot_of(static_cast<std::size_t>(first[p]), static_cast<std::size_t>(second[p]));
      while (q < old_key.size() && old_key[q] < key[p]) ++q;
      if (q < old_key.size() && old_key[q] == key[p]) {
        xi[p] = old_xi[q];
        roll[p] = old_roll[q];
      }
    }
  }
};

}  // namespace cosim::grain::dem
