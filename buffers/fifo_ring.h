#pragma once
// FifoRing: a first-in-first-out sequence in one contiguous array, addressed either by position
// from the oldest element or by a global id that counts every element ever pushed.
//
// The replay store keeps frames, actions and transitions this way: new ones are appended, the
// oldest leave first, and a stored index (a frame id, an action id) stays valid until its element
// is popped. Unlike std::deque it allocates only when it grows past its capacity, never in steady
// state, and the capacity can be reserved up-front for the rings whose size is known.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace skipframe {

template <typename T>
class FifoRing {
 public:
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::size_t capacity() const { return slots_.size(); }
  // Global id of the oldest element, and one past the newest.
  std::int64_t begin_id() const { return begin_id_; }
  std::int64_t end_id() const { return begin_id_ + static_cast<std::int64_t>(size_); }

  void reserve(std::size_t capacity) {
    if (capacity > slots_.size()) regrow(capacity);
  }

  // Records of `size` consecutive elements (an action's values, a physics state), pushed and
  // popped whole: the capacity is kept a multiple of `size`, so no record ever wraps around the
  // end of the array and &at_id(first) addresses all of it. Set before the first push.
  void set_record_size(std::size_t size) {
    if (size == 0 || !slots_.empty()) throw std::logic_error("FifoRing::set_record_size: set it once, before pushing");
    record_size_ = size;
  }
  std::size_t record_size() const { return record_size_; }

  void push_back(T value) {
    if (size_ == slots_.size()) regrow(slots_.empty() ? 64 : 2 * slots_.size());
    slots_[wrap(head_ + size_)] = std::move(value);
    ++size_;
  }

  void pop_front(std::size_t count = 1) {
    if (count > size_) throw std::logic_error("FifoRing::pop_front: more elements than stored");
    // Elements that own resources (memory blocks) release them now, not when overwritten.
    if constexpr (!std::is_trivially_destructible_v<T>) {
      for (std::size_t i = 0; i < count; ++i) (*this)[i] = T();
    }
    head_ = wrap(head_ + count);
    size_ -= count;
    begin_id_ += static_cast<std::int64_t>(count);
  }

  // Position 0 is the oldest element.
  T& operator[](std::size_t position) { return slots_[wrap(head_ + position)]; }
  const T& operator[](std::size_t position) const { return slots_[wrap(head_ + position)]; }
  T& front() { return (*this)[0]; }
  const T& front() const { return (*this)[0]; }
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }

  // By global id, which must lie in [begin_id(), end_id()).
  T& at_id(std::int64_t id) { return (*this)[static_cast<std::size_t>(id - begin_id_)]; }
  const T& at_id(std::int64_t id) const { return (*this)[static_cast<std::size_t>(id - begin_id_)]; }

  // Empties the ring; the next element pushed gets id `next_id` (restoring a saved ring).
  void reset(std::int64_t next_id) {
    pop_front(size_);
    head_ = 0;
    size_ = 0;
    begin_id_ = next_id;
  }

  std::size_t allocated_bytes() const { return slots_.capacity() * sizeof(T); }

 private:
  // head_ + position never exceeds 2 * capacity, so one conditional subtraction replaces a modulo.
  std::size_t wrap(std::size_t index) const { return index >= slots_.size() ? index - slots_.size() : index; }

  void regrow(std::size_t capacity) {
    capacity = (capacity + record_size_ - 1) / record_size_ * record_size_;
    std::vector<T> grown(capacity);
    for (std::size_t i = 0; i < size_; ++i) grown[i] = std::move((*this)[i]);
    slots_ = std::move(grown);
    head_ = 0;
  }

  std::vector<T> slots_;
  std::size_t record_size_ = 1;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::int64_t begin_id_ = 0;
};

}  // namespace skipframe
