#include "agents/nn/conv_trunk.h"

#include "core/util/errors.h"

namespace skipframe {

ConvTrunk::ConvTrunk(int in_channels, int image_size, int layers, int filters, bool channels_last)
    : in_channels_(in_channels), image_size_(image_size), layers_(layers), filters_(filters),
      channels_last_(channels_last) {
  int size = (image_size - 3) / 2 + 1;
  for (int i = 1; i < layers; ++i) size -= 2;
  if (image_size < 3 || size < 1) {
    usage_error("a {}-layer conv encoder needs larger frames than {}x{} (agent settings 'conv_layers', 'image_size')",
                layers, image_size, image_size);
  }
  output_size_ = size;
  for (int i = 0; i < layers; ++i) {
    auto options = torch::nn::Conv2dOptions(i == 0 ? in_channels : filters, filters, 3).stride(i == 0 ? 2 : 1);
    convs_.push_back(register_module("conv" + std::to_string(i), torch::nn::Conv2d(options)));
    if (channels_last_) {
      torch::NoGradGuard no_grad;
      convs_.back()->weight.set_data(convs_.back()->weight.contiguous(torch::MemoryFormat::ChannelsLast));
    }
  }
}

torch::Tensor ConvTrunk::forward(const torch::Tensor& obs) {
  torch::Tensor x = channels_last_ ? obs.contiguous(torch::MemoryFormat::ChannelsLast) : obs;
  // In-place ReLU: a convolution's backward needs its input, not its output.
  for (auto& conv : convs_) x = conv->forward(x).relu_();
  const std::int64_t batch = x.size(0);
  if (channels_last_) return x.permute({0, 2, 3, 1}).reshape({batch, -1});  // a view when x is NHWC
  return x.reshape({batch, -1});
}

std::int64_t ConvTrunk::output_dim() const {
  return static_cast<std::int64_t>(filters_) * output_size_ * output_size_;
}

std::shared_ptr<EncoderTrunk> ConvTrunk::make_twin() const {
  return std::make_shared<ConvTrunk>(in_channels_, image_size_, layers_, filters_, channels_last_);
}

}  // namespace skipframe
