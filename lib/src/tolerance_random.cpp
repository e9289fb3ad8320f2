// The counter-based random stream of a tolerance study (tolerance.hpp: "Reproducibility").
#include <algorithm>

#include "dualpeg/tolerance.hpp"

namespace dualpeg {
namespace {

constexpr double kTwoPow52 = 4503599627370496.0;
static_assert(kUniformMin == 0.5 / kTwoPow52 && kUniformMax == 1.0 - 0.5 / kTwoPow52);

// The Philox block of stream positions 2b and 2b + 1 of a sample.
std::array<std::uint32_t, 4> block(std::uint64_t seed, std::uint64_t sample, std::size_t b) {
  return philox4x32_10({static_cast<std::uint32_t>(sample), static_cast<std::uint32_t>(sample >> 32),
                        static_cast<std::uint32_t>(b), 0u},
                       {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)});
}
// The uniform of stream position k from its block: words 2(k mod 2), 2(k mod 2) + 1.
double to_uniform(const std::array<std::uint32_t, 4>& w, std::size_t k) {
  const std::size_t j = 2 * (k % 2);
  const std::uint64_t bits = ((std::uint64_t{w[j]} << 32) | w[j + 1]) >> 12;  // 52 bits
  return (static_cast<double>(bits) + 0.5) / kTwoPow52;
}

}  // namespace

std::array<std::uint32_t, 4> philox4x32_10(std::array<std::uint32_t, 4> ctr,
                                           std::array<std::uint32_t, 2> key) {
  // Salmon, Moraes, Dror, Shaw (SC'11), Random123's philox4x32 with R = 10.
  constexpr std::uint32_t M0 = 0xD2511F53u, M1 = 0xCD9E8D57u;
  constexpr std::uint32_t W0 = 0x9E3779B9u, W1 = 0xBB67AE85u;
  for (int round = 0; round < 10; ++round) {
    if (round > 0) key[0] += W0, key[1] += W1;
    const std::uint64_t p0 = std::uint64_t{M0} * ctr[0];
    const std::uint64_t p1 = std::uint64_t{M1} * ctr[2];
    const auto hi0 = static_cast<std::uint32_t>(p0 >> 32), lo0 = static_cast<std::uint32_t>(p0);
    const auto hi1 = static_cast<std::uint32_t>(p1 >> 32), lo1 = static_cast<std::uint32_t>(p1);
    ctr = {hi1 ^ ctr[1] ^ key[0], lo1, hi0 ^ ctr[3] ^ key[1], lo0};
  }
  return ctr;
}

double sample_uniform(std::uint64_t seed, std::uint64_t sample, Input i) {
  const auto k = static_cast<std::size_t>(index(i));
  return to_uniform(block(seed, sample, k / 2), k);
}

void draw_laws(std::span<const Distribution> laws, std::uint64_t seed, std::uint64_t sample,
               std::span<double> value, std::span<std::uint8_t> bin) {
  // Block by block, each of two positions (the last one of an odd count alone);
  // a block of fixed laws is not computed.
  for (std::size_t first = 0; first < laws.size(); first += 2) {
    const std::size_t end = std::min(laws.size(), first + 2);
    const auto spread = [&](std::size_t k) { return laws[k].spread(); };
    const bool any = spread(first) || (end > first + 1 && spread(first + 1));
    const auto w = any ? block(seed, sample, first / 2) : std::array<std::uint32_t, 4>{};
    for (std::size_t k = first; k < end; ++k) {
      if (!spread(k)) {
        value[k] = laws[k].low();  // a fixed law's value
        bin[k] = 0;
        continue;
      }
      const double u = to_uniform(w, k);
      value[k] = laws[k].quantile(u);
      bin[k] = static_cast<std::uint8_t>(std::min(kBins - 1, static_cast<int>(u * kBins)));
    }
  }
}

SampleInputs draw(const Study& st, std::uint64_t seed, std::uint64_t sample) {
  SampleInputs in;
  draw_laws(st.inputs, seed, sample, in.value, in.bin);
  return in;
}

}  // namespace dualpeg
