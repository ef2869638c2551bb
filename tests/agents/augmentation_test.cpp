// Augmentations: crop and shift offsets in range and uniform (every offset occurs, the mean is
// centred, fixed seed), one window for all stacked frames of a sample, separate windows for obs
// and next_obs, center crop and identity exact, replicate padding of the shift.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include <algorithm>
#include <set>

#include "augment/augmentation.h"
#include "augment/window_augmentation.h"
#include "augment/augmentation_registry.h"
#include "core/util/errors.h"

namespace skipframe {
namespace {

constexpr int kFrames = 3, kChannels = 3 * kFrames, kSize = 100, kCrop = 84;

// Each sample's planes encode coordinates: plane 3f holds the row, 3f+1 the column, 3f+2 the
// sample index plus 50 f, so an output pixel tells where it was read from.
std::vector<std::uint8_t> coordinate_frames(int count) {
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(count) * kChannels * kSize * kSize);
  for (int n = 0; n < count; ++n)
    for (int c = 0; c < kChannels; ++c)
      for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
          const int value = c % 3 == 0 ? y : c % 3 == 1 ? x : (n % 50) + 50 * (c / 3);
          pixels[((static_cast<std::size_t>(n) * kChannels + c) * kSize + y) * kSize + x] = static_cast<std::uint8_t>(value);
        }
  return pixels;
}

// The float output back to bytes.
torch::Tensor as_bytes(const torch::Tensor& out) { return (out * 255.0).round().to(torch::kInt32); }

// The window augmentations, as the class that draws their windows.
std::unique_ptr<WindowAugmentation> make_window(const std::string& name, const AugmentationOptions& o) {
  std::unique_ptr<Augmentation> made = make_augmentation(name, o);
  auto* window = dynamic_cast<WindowAugmentation*>(made.get());
  if (window == nullptr) throw std::logic_error(name + " is not a window augmentation");
  made.release();
  return std::unique_ptr<WindowAugmentation>(window);
}

AugmentationOptions options(std::uint64_t seed = 123) {
  AugmentationOptions o;
  o.output_size = kCrop;
  o.seed = seed;
  return o;
}

TEST(RandomCrop, OffsetsCoverTheRangeUniformlyAndAreCentred) {
  auto crop = make_window("random_crop", options());
  const int draws = 4000;
  const std::vector<SampleWindow> windows = crop->draw_windows(draws, kSize, kSize);
  std::vector<int> top_counts(kSize - kCrop + 1), left_counts(kSize - kCrop + 1);
  double top_sum = 0.0, left_sum = 0.0;
  for (const SampleWindow& w : windows) {
    ASSERT_GE(w.top, 0);
    ASSERT_LE(w.top, kSize - kCrop);
    ASSERT_GE(w.left, 0);
    ASSERT_LE(w.left, kSize - kCrop);
    ++top_counts[w.top];
    ++left_counts[w.left];
    top_sum += w.top;
    left_sum += w.left;
  }
  for (int offset = 0; offset <= kSize - kCrop; ++offset) {
    EXPECT_GT(top_counts[offset], 0) << offset;
    EXPECT_GT(left_counts[offset], 0) << offset;
  }
  // Uniform on 0..16: mean 8, standard error 4.9 / sqrt(4000) = 0.08.
  EXPECT_NEAR(top_sum / draws, 8.0, 0.4);
  EXPECT_NEAR(left_sum / draws, 8.0, 0.4);
}

TEST(RandomCrop, OneWindowForAllStackedFramesAndPixelsReadFromIt) {
  const int count = 32;
  const std::vector<std::uint8_t> pixels = coordinate_frames(count);
  auto crop = make_window("random_crop", options(5));
  const torch::Tensor out = crop->augment(pixels.data(), count, kChannels, kSize, kSize, torch::kCPU);
  ASSERT_EQ(out.sizes(), (std::vector<std::int64_t>{count, kChannels, kCrop, kCrop}));
  ASSERT_EQ(out.scalar_type(), torch::kFloat);
  const torch::Tensor bytes = as_bytes(out);
  std::set<std::pair<int, int>> distinct;
  for (int n = 0; n < count; ++n) {
    const int top = bytes[n][0][0][0].item<int>();
    const int left = bytes[n][1][0][0].item<int>();
    distinct.insert({top, left});
    const torch::Tensor rows = torch::arange(top, top + kCrop, torch::kInt32).view({kCrop, 1}).expand({kCrop, kCrop});
    const torch::Tensor cols = torch::arange(left, left + kCrop, torch::kInt32).view({1, kCrop}).expand({kCrop, kCrop});
    for (int f = 0; f < kFrames; ++f) {
      EXPECT_TRUE(torch::equal(bytes[n][3 * f], rows)) << "sample " << n << " frame " << f;
      EXPECT_TRUE(torch::equal(bytes[n][3 * f + 1], cols)) << "sample " << n << " frame " << f;
      EXPECT_TRUE((bytes[n][3 * f + 2] == n % 50 + 50 * f).all().item<bool>());  // its own sample and frame
    }
  }
  EXPECT_GT(distinct.size(), 10u);  // samples get their own windows
}

TEST(RandomCrop, ObsAndNextObsGetSeparateWindows) {
  const int count = 16;
  const std::vector<std::uint8_t> pixels = coordinate_frames(count);
  auto crop = make_window("random_crop", options(9));
  const torch::Tensor pair = as_bytes(crop->augment_pair(pixels.data(), pixels.data(), count, kChannels, kSize, kSize, torch::kCPU));
  ASSERT_EQ(pair.size(0), 2 * count);
  int different = 0;
  for (int n = 0; n < count; ++n) {
    different += !torch::equal(pair[n][0][0], pair[count + n][0][0]) || !torch::equal(pair[n][1][0], pair[count + n][1][0]);
  }
  EXPECT_GT(different, count / 2);
  // augment_pair draws exactly what two augment() calls draw.
  auto a = make_window("random_crop", options(9));
  const torch::Tensor first = a->augment(pixels.data(), count, kChannels, kSize, kSize, torch::kCPU);
  const torch::Tensor second = a->augment(pixels.data(), count, kChannels, kSize, kSize, torch::kCPU);
  EXPECT_TRUE(torch::equal(as_bytes(torch::cat({first, second})), pair));
}

TEST(CenterCrop, ExactlyTheMiddleWindowScaledBy255) {
  const int count = 3;
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(count) * kChannels * kSize * kSize);
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<std::uint8_t>((i * 2654435761u) >> 7);
  auto center = make_window("center_crop", options());
  EXPECT_TRUE(center->is_deterministic());
  const torch::Tensor out = center->augment(pixels.data(), count, kChannels, kSize, kSize, torch::kCPU);
  const torch::Tensor input = torch::from_blob(pixels.data(), {count, kChannels, kSize, kSize}, torch::kUInt8);
  const int start = (kSize - kCrop) / 2;  // 8
  const torch::Tensor expected = input.slice(2, start, start + kCrop).slice(3, start, start + kCrop).to(torch::kFloat) / 255.0f;
  EXPECT_TRUE(torch::equal(out, expected));
  // The evaluation transform of every strategy is this center crop.
  for (const std::string name : {"random_crop", "random_shift"}) {
    EXPECT_TRUE(torch::equal(make_window(name, options())->evaluate(pixels.data(), count, kChannels, kSize, kSize, torch::kCPU), expected)) << name;
  }
}

TEST(Augmentations, ChannelsLastOutputHoldsTheSameValues) {
  const int count = 5;
  const std::vector<std::uint8_t> pixels = coordinate_frames(count);
  for (const std::string name : {"identity", "center_crop", "random_crop", "random_shift"}) {
    auto nchw = make_window(name, options(4));
    auto nhwc = make_window(name, options(4));
    nhwc->set_channels_last(true);
    const torch::Tensor a = nchw->augment(pixels.data(), count, kChannels, kSize, kSize, torch::kCPU);
    const torch::Tensor b = nhwc->augment(pixels.data(), count, kChannels, kSize, kSize, torch::kCPU);
    EXPECT_TRUE(a.is_contiguous()) << name;
    EXPECT_TRUE(b.is_contiguous(torch::MemoryFormat::ChannelsLast)) << name;
    EXPECT_TRUE(torch::equal(a, b)) << name;
  }
}

TEST(Identity, TheWholeFrame) {
  const std::vector<std::uint8_t> pixels = coordinate_frames(2);
  auto identity = make_window("identity", options());
  const torch::Tensor out = identity->augment(pixels.data(), 2, kChannels, kSize, kSize, torch::kCPU);
  const torch::Tensor input = torch::from_blob(const_cast<std::uint8_t*>(pixels.data()), {2, kChannels, kSize, kSize}, torch::kUInt8);
  EXPECT_TRUE(torch::equal(out, input.to(torch::kFloat) / 255.0f));
  EXPECT_EQ(identity->output_size(kSize), kSize);
}

TEST(RandomShift, ShiftsCoverMinusPadToPadAndPaddingReplicatesTheBorder) {
  auto shift = make_window("random_shift", options(77));
  const int draws = 2000;
  std::vector<int> counts(9);
  double sum = 0.0;
  const int center = (kSize - kCrop) / 2;
  for (const SampleWindow& w : shift->draw_windows(draws, kSize, kSize)) {
    const int dy = w.top - center + 4, dx = w.left - center + 4;
    ASSERT_GE(dy, 0);
    ASSERT_LE(dy, 8);
    ASSERT_GE(dx, 0);
    ASSERT_LE(dx, 8);
    ++counts[dy];
    sum += dy;
  }
  for (int d = 0; d <= 8; ++d) EXPECT_GT(counts[d], 0) << d;
  EXPECT_NEAR(sum / draws, 4.0, 0.3);

  // Pixels: row r of the output reads clamp(top + r) inside the center window [8, 91].
  const int count = 24;
  const std::vector<std::uint8_t> pixels = coordinate_frames(count);
  const torch::Tensor bytes = as_bytes(shift->augment(pixels.data(), count, kChannels, kSize, kSize, torch::kCPU));
  bool saw_padding = false;
  for (int n = 0; n < count; ++n) {
    // Recover the shift from an interior pixel (row 40 is never clamped for |shift| <= 4).
    const int top = bytes[n][0][40][40].item<int>() - 40;
    const int left = bytes[n][1][40][40].item<int>() - 40;
    for (int f = 0; f < kFrames; ++f) {
      for (int r = 0; r < kCrop; r += 7) {
        EXPECT_EQ(bytes[n][3 * f][r][0].item<int>(), std::clamp(top + r, center, center + kCrop - 1));
        EXPECT_EQ(bytes[n][3 * f + 1][0][r].item<int>(), std::clamp(left + r, center, center + kCrop - 1));
      }
    }
    saw_padding = saw_padding || top != center || left != center;
  }
  EXPECT_TRUE(saw_padding);
}

TEST(Augmentations, RegistryAndErrors) {
  const std::vector<std::string> names = augmentation_names();
  for (const char* name : {"identity", "center_crop", "random_crop", "random_shift", "cutout"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  try {
    make_augmentation("flip", options());
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("'flip'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("random_crop"), std::string::npos);
  }
  auto crop = make_window("random_crop", options());
  std::vector<std::uint8_t> small(9 * 50 * 50);
  EXPECT_THROW(crop->augment(small.data(), 1, 9, 50, 50, torch::kCPU), UsageError);
}

TEST(Augmentations, GeneratorStateRoundTrips) {
  auto a = make_window("random_crop", options(3));
  a->draw_windows(10, kSize, kSize);
  const std::string state = a->rng_state();
  const auto first = a->draw_windows(20, kSize, kSize);
  auto b = make_window("random_crop", options(999));
  b->set_rng_state(state);
  const auto second = b->draw_windows(20, kSize, kSize);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(first[i].top, second[i].top);
    EXPECT_EQ(first[i].left, second[i].left);
  }
}

}  // namespace
}  // namespace skipframe
