#pragma once
// ModuleStateVisitor: one list of an agent's state (modules, optimizers, tensors, generators,
// counters, byte strings) serves both save and load: the agent visits its state once, in
// visit_state(), and the writer stores what the reader restores, key for key, so the two can
// never drift apart. Keys name entries of a LibTorch archive (agent.pt).
#include <torch/nn/module.h>
#include <torch/optim/optimizer.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include <ATen/core/Generator.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace skipframe {

class ModuleStateVisitor {
 public:
  virtual ~ModuleStateVisitor() = default;
  virtual void module(const std::string& key, torch::nn::Module& module) = 0;
  virtual void optimizer(const std::string& key, torch::optim::Optimizer& optimizer) = 0;
  // A tensor kept in place (loading copies into it without recording a gradient).
  virtual void tensor(const std::string& key, torch::Tensor& tensor) = 0;
  virtual void generator(const std::string& key, at::Generator& generator) = 0;
  virtual void integers(const std::string& key, const std::vector<std::int64_t*>& values) = 0;
  // State held as text by its owner (an augmentation's generator): get for saving, set for loading.
  virtual void text(const std::string& key, const std::function<std::string()>& get,
                    const std::function<void(const std::string&)>& set) = 0;
};

class ModuleStateWriter : public ModuleStateVisitor {
 public:
  void module(const std::string& key, torch::nn::Module& module) override;
  void optimizer(const std::string& key, torch::optim::Optimizer& optimizer) override;
  void tensor(const std::string& key, torch::Tensor& tensor) override;
  void generator(const std::string& key, at::Generator& generator) override;
  void integers(const std::string& key, const std::vector<std::int64_t*>& values) override;
  void text(const std::string& key, const std::function<std::string()>& get,
            const std::function<void(const std::string&)>& set) override;
  torch::serialize::OutputArchive& archive() { return archive_; }

 private:
  torch::serialize::OutputArchive archive_;
};

// Reads what a ModuleStateWriter wrote; a missing key or a shape that does not fit throws
// c10::Error (the agent turns it into one UsageError naming the file).
class ModuleStateReader : public ModuleStateVisitor {
 public:
  explicit ModuleStateReader(torch::serialize::InputArchive& archive) : archive_(archive) {}
  void module(const std::string& key, torch::nn::Module& module) override;
  void optimizer(const std::string& key, torch::optim::Optimizer& optimizer) override;
  void tensor(const std::string& key, torch::Tensor& tensor) override;
  void generator(const std::string& key, at::Generator& generator) override;
  void integers(const std::string& key, const std::vector<std::int64_t*>& values) override;
  void text(const std::string& key, const std::function<std::string()>& get,
            const std::function<void(const std::string&)>& set) override;

 private:
  torch::serialize::InputArchive& archive_;
};

}  // namespace skipframe
