#pragma once
// The storage of a Trial's per-sample arrays (marker coordinates, validity, residuals, camera masks,
// analog samples): one contiguous array of numbers. Its memory comes from the trial layer's own
// allocator, which maps large arrays in huge pages and keeps freed blocks for the next trial
// (reading a trial into fresh 4 KiB pages is bounded by page faults, not by decoding).
#include <cstddef>
#include <cstdint>
#include <span>

namespace gaitcmp {

template <class T>
class SampleArray {
public:
    using value_type = T;
    using iterator = T*;
    using const_iterator = const T*;

    SampleArray() noexcept = default;
    SampleArray(std::size_t n, T value);
    SampleArray(const SampleArray& other);
    SampleArray(SampleArray&& other) noexcept;
    SampleArray& operator=(const SampleArray& other);
    SampleArray& operator=(SampleArray&& other) noexcept;
    ~SampleArray();

    std::size_t size() const noexcept { return size_; }
    bool empty() const noexcept { return size_ == 0; }
    T* data() noexcept { return data_; }
    const T* data() const noexcept { return data_; }
    T& operator[](std::size_t i) noexcept { return data_[i]; }
    const T& operator[](std::size_t i) const noexcept { return data_[i]; }
    T* begin() noexcept { return data_; }
    T* end() noexcept { return data_ + size_; }
    const T* begin() const noexcept { return data_; }
    const T* end() const noexcept { return data_ + size_; }
    std::span<T> span() noexcept { return {data_, size_}; }
    std::span<const T> span() const noexcept { return {data_, size_}; }

    // n elements, each equal to value.
    void assign(std::size_t n, T value);
    // n elements: the first min(n, size()) kept, the others equal to value.
    void resize(std::size_t n, T value = T{});
    // n elements, left uninitialised (the contents are discarded): for a decoder that writes every
    // element, which then passes over the memory once instead of twice.
    void resize_for_overwrite(std::size_t n);

    bool operator==(const SampleArray& other) const noexcept;

private:
    T* data_ = nullptr;
    std::size_t size_ = 0;
};

extern template class SampleArray<float>;
extern template class SampleArray<std::uint8_t>;

// Returns the memory of freed sample arrays, which is kept for the next trial (up to 64 MiB), to the
// system.
void release_sample_memory() noexcept;

}  // namespace gaitcmp
