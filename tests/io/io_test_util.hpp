#pragma once
/// Small helpers for reader tests: byte builders for binary formats and refusal checks.

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

#include "papercraft/core/error.hpp"
#include "papercraft/io/read_mesh.hpp"

namespace papercraft::test {

/// Appends values to a byte string in either byte order.
class Bytes {
  public:
    explicit Bytes(bool big_endian = false) : big_(big_endian) {}
    Bytes& text(const std::string& s) {
        data_ += s;
        return *this;
    }
    template <class T>
    Bytes& put(T value) {
        char b[sizeof(T)];
        std::memcpy(b, &value, sizeof(T));
        if (big_)
            for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
        data_.append(b, sizeof(T));
        return *this;
    }
    Bytes& i32(std::int32_t v) { return put(v); }
    Bytes& u32(std::uint32_t v) { return put(v); }
    Bytes& f32(float v) { return put(v); }
    const std::string& str() const { return data_; }

  private:
    bool big_;
    std::string data_;
};

/// Reads `bytes` as `format` under the name `name`.
inline TriMesh read(const std::string& bytes, MeshFormat format,
                    const std::string& name = "mesh.dat", ReadStats* stats = nullptr) {
    return read_mesh_bytes(bytes, format, name, stats);
}

/// The message of the InvalidInputError that reading `bytes` throws, or "" if it does not.
inline std::string refusal(const std::string& bytes, MeshFormat format,
                           const std::string& name = "bad.dat") {
    try {
        read_mesh_bytes(bytes, format, name);
    } catch (const InvalidInputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace papercraft::test

/// Expects reading to be refused with one line that starts with `prefix` (e.g. "bad.obj:3: ")
/// and contains `words`.
#define EXPECT_REFUSED(bytes, format, name, prefix, words)                               \
    do {                                                                                 \
        const std::string msg_ = ::papercraft::test::refusal((bytes), (format), (name)); \
        EXPECT_EQ(msg_.rfind((prefix), 0), 0u) << "message: " << msg_;                   \
        EXPECT_NE(msg_.find((words)), std::string::npos) << "message: " << msg_;         \
        EXPECT_EQ(msg_.find('\n'), std::string::npos) << "message: " << msg_;            \
    } while (0)
