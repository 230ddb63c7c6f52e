#include "gaitcmp/sample_array.hpp"

#include <algorithm>
#include <utility>

#include "bulk_allocator.hpp"

namespace gaitcmp {

namespace {

template <class T>
T* allocate_elements(std::size_t n) {
    return n == 0 ? nullptr : static_cast<T*>(bulk::allocate(n * sizeof(T)));
}

}  // namespace

template <class T>
SampleArray<T>::SampleArray(std::size_t n, T value) : data_(allocate_elements<T>(n)), size_(n) {
    std::fill_n(data_, n, value);
}

template <class T>
SampleArray<T>::SampleArray(const SampleArray& other) : data_(allocate_elements<T>(other.size_)), size_(other.size_) {
    std::copy_n(other.data_, size_, data_);
}

template <class T>
SampleArray<T>::SampleArray(SampleArray&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}

template <class T>
SampleArray<T>& SampleArray<T>::operator=(const SampleArray& other) {
    if (this != &other) {
        SampleArray copy(other);
        *this = std::move(copy);
    }
    return *this;
}

template <class T>
SampleArray<T>& SampleArray<T>::operator=(SampleArray&& other) noexcept {
    if (this != &other) {
        bulk::deallocate(data_, size_ * sizeof(T));
        data_ = std::exchange(other.data_, nullptr);
        size_ = std::exchange(other.size_, 0);
    }
    return *this;
}

template <class T>
SampleArray<T>::~SampleArray() {
    bulk::deallocate(data_, size_ * sizeof(T));
}

template <class T>
void SampleArray<T>::assign(std::size_t n, T value) {
    resize_for_overwrite(n);
    std::fill_n(data_, n, value);
}

template <class T>
void SampleArray<T>::resize(std::size_t n, T value) {
    if (n == size_) return;
    SampleArray grown;
    grown.resize_for_overwrite(n);
    const std::size_t kept = std::min(n, size_);
    std::copy_n(data_, kept, grown.data_);
    std::fill(grown.data_ + kept, grown.data_ + n, value);
    *this = std::move(grown);
}

template <class T>
void SampleArray<T>::resize_for_overwrite(std::size_t n) {
    if (n == size_) return;
    T* fresh = allocate_elements<T>(n);
    bulk::deallocate(data_, size_ * sizeof(T));
    data_ = fresh;
    size_ = n;
}

template <class T>
bool SampleArray<T>::operator==(const SampleArray& other) const noexcept {
    return size_ == other.size_ && std::equal(data_, data_ + size_, other.data_);
}

template class SampleArray<float>;
template class SampleArray<std::uint8_t>;

void release_sample_memory() noexcept { bulk::release_cache(); }

}  // namespace gaitcmp
