#include "augment/augmentation.h"

#include <ATen/Parallel.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <sstream>

#include "core/errors.h"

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

// One output row of one sample, all channels: out_row[c][x] (NCHW) or out_row[x][c] (NHWC).
template <typename Out, typename Convert>
void gather_sample(const std::uint8_t* sample, int channels, int height, int width, const SampleWindow& w, int size,
                   bool channels_last, std::vector<int>& cols, std::vector<Out>& staging, Out* out, Convert convert) {
  const std::int64_t plane_in = static_cast<std::int64_t>(height) * width;
  const std::int64_t plane_out = static_cast<std::int64_t>(size) * size;
  for (int x = 0; x < size; ++x) cols[x] = std::clamp(w.left + x, w.col_min, w.col_max);
  const bool contiguous_cols = cols[size - 1] - cols[0] == size - 1;  // no clamping: plain row reads
  for (int y = 0; y < size; ++y) {
    const std::int64_t row = static_cast<std::int64_t>(std::clamp(w.top + y, w.row_min, w.row_max)) * width;
    for (int c = 0; c < channels; ++c) {
      // NCHW writes straight into the output; NHWC stages the C rows (in L1) and interleaves them.
      Out* d = channels_last ? staging.data() + static_cast<std::int64_t>(c) * size
                             : out + c * plane_out + static_cast<std::int64_t>(y) * size;
      const std::uint8_t* src = sample + c * plane_in + row;
      if (contiguous_cols) {
        src += cols[0];
        for (int x = 0; x < size; ++x) d[x] = convert(src[x]);
      } else {
        for (int x = 0; x < size; ++x) d[x] = convert(src[cols[x]]);
      }
    }
    if (channels_last) {
      Out* d = out + static_cast<std::int64_t>(y) * size * channels;
      for (int x = 0; x < size; ++x)
        for (int c = 0; c < channels; ++c) d[x * channels + c] = staging[static_cast<std::size_t>(c) * size + x];
    }
  }
}

template <typename Out, typename Convert>
void gather_into(const std::vector<const std::uint8_t*>& samples, int channels, int height, int width,
                 const std::vector<SampleWindow>& windows, int size, bool channels_last, Out* out, Convert convert) {
  const std::int64_t sample_out = static_cast<std::int64_t>(channels) * size * size;
  at::parallel_for(0, static_cast<std::int64_t>(samples.size()), 1, [&](std::int64_t begin, std::int64_t end) {
    std::vector<int> cols(size);
    std::vector<Out> staging(static_cast<std::size_t>(channels) * size);
    for (std::int64_t n = begin; n < end; ++n) {
      gather_sample(samples[n], channels, height, width, windows[n], size, channels_last, cols, staging,
                    out + n * sample_out, convert);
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
  const std::int64_t n = static_cast<std::int64_t>(samples.size());
  // Allocated in memory order, returned as a [N, C, S, S] view.
  const std::vector<std::int64_t> shape = channels_last ? std::vector<std::int64_t>{n, output_size, output_size, channels}
                                                        : std::vector<std::int64_t>{n, channels, output_size, output_size};
  const auto as_nchw = [channels_last](const torch::Tensor& t) { return channels_last ? t.permute({0, 3, 1, 2}) : t; };
  if (device.is_cpu()) {
    // Straight to float on the CPU: one pass instead of crop, convert, scale and transpose.
    torch::Tensor out = torch::empty(shape, torch::kFloat);
    const auto& table = byte_to_unit();
    gather_into(samples, channels, height, width, windows, output_size, channels_last, out.data_ptr<float>(),
                [&table](std::uint8_t v) { return table[v]; });
    return as_nchw(out);
  }
  // Accelerators: move the (4x smaller) cropped bytes, convert there.
  torch::Tensor bytes = torch::empty(shape, torch::kUInt8);
  gather_into(samples, channels, height, width, windows, output_size, channels_last, bytes.data_ptr<std::uint8_t>(),
              [](std::uint8_t v) { return v; });
  return as_nchw(bytes.to(device).to(torch::kFloat).div_(255.0f));
}

Augmentation::Augmentation(std::string name, int output_size, std::uint64_t seed)
    : name_(std::move(name)), output_size_(output_size), rng_(seed) {}

void Augmentation::check_input(int height, int width) const {
  const int size = output_size(height);
  if (height < size || width < size) {
    usage_error("augmentation '{}' crops to {}x{} but the frames are {}x{} (render at least the crop size)", name_,
                size, size, height, width);
  }
}

SampleWindow Augmentation::center_window(int height, int width) const {
  const int size = output_size(height);
  SampleWindow w;
  w.top = (height - size) / 2;  // kornia CenterCrop and RAD's center_crop_image: floor
  w.left = (width - size) / 2;
  w.row_max = height - 1;
  w.col_max = width - 1;
  return w;
}

std::vector<SampleWindow> Augmentation::draw_windows(int count, int height, int width) {
  check_input(height, width);
  std::vector<SampleWindow> windows(count);
  for (SampleWindow& w : windows) w = random_window(height, width, rng_);
  return windows;
}

torch::Tensor Augmentation::augment(const std::uint8_t* pixels, int count, int channels, int height, int width,
                                    const torch::Device& device) {
  return augment_pair(pixels, nullptr, count, channels, height, width, device);
}

torch::Tensor Augmentation::center(const std::uint8_t* pixels, int count, int channels, int height, int width,
                                   const torch::Device& device) const {
  return center_pair(pixels, nullptr, count, channels, height, width, device);
}

torch::Tensor Augmentation::augment_pair(const std::uint8_t* first, const std::uint8_t* second, int count,
                                         int channels, int height, int width, const torch::Device& device) {
  if (is_deterministic()) return center_pair(first, second, count, channels, height, width, device);
  std::vector<const std::uint8_t*> samples;
  append_sample_pointers(first, count, channels, height, width, samples);
  std::vector<SampleWindow> windows = draw_windows(count, height, width);
  if (second != nullptr) {
    append_sample_pointers(second, count, channels, height, width, samples);
    const std::vector<SampleWindow> more = draw_windows(count, height, width);
    windows.insert(windows.end(), more.begin(), more.end());
  }
  return gather_windows(samples, channels, height, width, windows, output_size(height), device, channels_last_);
}

torch::Tensor Augmentation::center_pair(const std::uint8_t* first, const std::uint8_t* second, int count,
                                        int channels, int height, int width, const torch::Device& device) const {
  check_input(height, width);
  std::vector<const std::uint8_t*> samples;
  append_sample_pointers(first, count, channels, height, width, samples);
  if (second != nullptr) append_sample_pointers(second, count, channels, height, width, samples);
  const std::vector<SampleWindow> windows(samples.size(), center_window(height, width));
  return gather_windows(samples, channels, height, width, windows, output_size(height), device, channels_last_);
}

std::string Augmentation::rng_state() const {
  std::ostringstream out;
  out << rng_;
  return out.str();
}

void Augmentation::set_rng_state(const std::string& state) {
  std::istringstream in(state);
  in >> rng_;
  if (in.fail()) throw std::runtime_error("augmentation '" + name_ + "': corrupt generator state");
}

}  // namespace skipframe
