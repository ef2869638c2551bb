#include "augment/window_augmentation.h"

#include <ATen/Parallel.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <sstream>

#include "core/util/errors.h"

namespace skipframe {

namespace {

// float(v) / 255 exactly as the reference's obs / 255. (division, not a reciprocal multiply).
const std::array<float, 256>& byte_to_unit() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int v = 0; v < 256; ++v) t[v] = static_cast<float>(v) / 255.0f;
    return t;
  }();
  return table;
}

template <typename Out, typename Convert>
void gather_into(const std::vector<const std::uint8_t*>& samples, int channels, int height, int width,
                 const std::vector<SampleWindow>& windows, int size, Out* out, Convert convert) {
  const std::int64_t plane_in = static_cast<std::int64_t>(height) * width;
  const std::int64_t plane_out = static_cast<std::int64_t>(size) * size;
  at::parallel_for(0, static_cast<std::int64_t>(samples.size()), 1, [&](std::int64_t begin, std::int64_t end) {
    std::vector<int> cols(size);
    for (std::int64_t n = begin; n < end; ++n) {
      const SampleWindow& w = windows[n];
      for (int x = 0; x < size; ++x) cols[x] = std::clamp(w.left + x, w.col_min, w.col_max);
      const bool contiguous_cols = cols[size - 1] - cols[0] == size - 1;  // no clamping: plain row reads
      for (int c = 0; c < channels; ++c) {
        const std::uint8_t* plane = samples[n] + c * plane_in;
        Out* dst = out + (n * channels + c) * plane_out;
        for (int y = 0; y < size; ++y) {
          const std::uint8_t* row = plane + static_cast<std::int64_t>(std::clamp(w.top + y, w.row_min, w.row_max)) * width;
          Out* d = dst + static_cast<std::int64_t>(y) * size;
          if (contiguous_cols) {
            const std::uint8_t* s = row + cols[0];
            for (int x = 0; x < size; ++x) d[x] = convert(s[x]);
          } else {
            for (int x = 0; x < size; ++x) d[x] = convert(row[cols[x]]);
          }
        }
      }
    }
  });
}

}  // namespace

void append_sample_pointers(const std::uint8_t* pixels, int count, int channels, int height, int width,
                            std::vector<const std::uint8_t*>& out) {
  const std::int64_t sample = static_cast<std::int64_t>(channels) * height * width;
  for (int n = 0; n < count; ++n) out.push_back(pixels + n * sample);
}

torch::Tensor gather_windows(const std::vector<const std::uint8_t*>& samples, int channels, int height, int width,
                             const std::vector<SampleWindow>& windows, int output_size, const torch::Device& device,
                             bool channels_last) {
  if (windows.size() != samples.size()) {
    throw std::invalid_argument(fmt::format("gather_windows: {} windows for {} samples", windows.size(), samples.size()));
  }
  const std::vector<std::int64_t> shape = {static_cast<std::int64_t>(samples.size()), channels, output_size, output_size};
  // Rows are gathered plane by plane (contiguous reads and writes); the NHWC interleave is left to
  // LibTorch's transpose, measured faster here than an interleaving gather (18 vs 25 ms at 2 x 128).
  const auto layout = [channels_last](const torch::Tensor& t) {
    return channels_last ? t.contiguous(torch::MemoryFormat::ChannelsLast) : t;
  };
  if (device.is_cpu()) {
    // Straight to float on the CPU: one pass for crop, convert and scale.
    torch::Tensor out = torch::empty(shape, torch::kFloat);
    const auto& table = byte_to_unit();
    gather_into(samples, channels, height, width, windows, output_size, out.data_ptr<float>(),
                [&table](std::uint8_t v) { return table[v]; });
    return layout(out);
  }
  // Accelerators: move the (4x smaller) cropped bytes, convert there.
  torch::Tensor bytes = torch::empty(shape, torch::kUInt8);
  gather_into(samples, channels, height, width, windows, output_size, bytes.data_ptr<std::uint8_t>(),
              [](std::uint8_t v) { return v; });
  return layout(bytes.to(device).to(torch::kFloat).div_(255.0f));
}

WindowAugmentation::WindowAugmentation(std::string name, int output_size, std::uint64_t seed)
    : name_(std::move(name)), output_size_(output_size), rng_(seed) {}

void WindowAugmentation::check_input(int height, int width) const {
  const int size = output_size(height);
  if (height < size || width < size) {
    usage_error("augmentation '{}' crops to {}x{} but the frames are {}x{} (render at least the crop size)", name_,
                size, size, height, width);
  }
}

SampleWindow WindowAugmentation::center_window(int height, int width) const {
  const int size = output_size(height);
  SampleWindow w;
  w.top = (height - size) / 2;  // kornia CenterCrop and RAD's center_crop_image: floor
  w.left = (width - size) / 2;
  w.row_max = height - 1;
  w.col_max = width - 1;
  return w;
}

std::vector<SampleWindow> WindowAugmentation::draw_windows(int count, int height, int width) {
  check_input(height, width);
  std::vector<SampleWindow> windows(count);
  for (SampleWindow& w : windows) w = random_window(height, width, rng_);
  return windows;
}

torch::Tensor WindowAugmentation::augment_pair(const std::uint8_t* first, const std::uint8_t* second, int count,
                                         int channels, int height, int width, const torch::Device& device) {
  if (is_deterministic()) return evaluate_pair(first, second, count, channels, height, width, device);
  std::vector<const std::uint8_t*> samples;
  append_sample_pointers(first, count, channels, height, width, samples);
  std::vector<SampleWindow> windows = draw_windows(count, height, width);
  if (second != nullptr) {
    append_sample_pointers(second, count, channels, height, width, samples);
    const std::vector<SampleWindow> more = draw_windows(count, height, width);
    windows.insert(windows.end(), more.begin(), more.end());
  }
  return gather_windows(samples, channels, height, width, windows, output_size(height), device, channels_last());
}

torch::Tensor WindowAugmentation::evaluate_pair(const std::uint8_t* first, const std::uint8_t* second, int count,
                                        int channels, int height, int width, const torch::Device& device) const {
  check_input(height, width);
  std::vector<const std::uint8_t*> samples;
  append_sample_pointers(first, count, channels, height, width, samples);
  if (second != nullptr) append_sample_pointers(second, count, channels, height, width, samples);
  const std::vector<SampleWindow> windows(samples.size(), center_window(height, width));
  return gather_windows(samples, channels, height, width, windows, output_size(height), device, channels_last());
}

std::string WindowAugmentation::rng_state() const {
  std::ostringstream out;
  out << rng_;
  return out.str();
}

void WindowAugmentation::set_rng_state(const std::string& state) {
  std::istringstream in(state);
  in >> rng_;
  if (in.fail()) throw std::runtime_error("augmentation '" + name_ + "': corrupt generator state");
}

}  // namespace skipframe
