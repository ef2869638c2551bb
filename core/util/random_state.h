#pragma once
// A bit-exact clone of numpy's legacy np.random.RandomState for the draws dm_control's tasks make,
// so that a seed gives the initial state dm_control gives for the same seed.
//
// numpy seeds MT19937 with init_genrand(seed), which is std::mt19937(seed); random_sample() builds a
// 53-bit double from two 32-bit outputs; randn() is the polar Box-Muller with one cached value.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace skipframe {

class RandomState {
 public:
  explicit RandomState(std::uint32_t seed = 0);

  void seed(std::uint32_t seed);

  double random_sample();                   // U[0, 1), 53 bits
  double uniform(double low, double high);  // low + (high - low) * random_sample()
  double randn();                           // standard normal, numpy's legacy_gauss
  std::vector<double> randn(int count);
  std::uint32_t next_uint32() { return engine_(); }

  // Full generator state as text (engine words, cached Gaussian), for checkpoints.
  std::string serialize() const;
  void deserialize(const std::string& text);

 private:
  std::mt19937 engine_;
  bool has_cached_gauss_ = false;
  double cached_gauss_ = 0.0;
};

}  // namespace skipframe
