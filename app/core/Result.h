// Result<T>: the one error type of Saccade. Expected failures (bad input, no device, bad file) are
// values carrying a code and a one-line human-readable message; nothing throws across module edges.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace saccade::core {

enum class ErrorCode {
  Usage,     // bad command line: exit 2
  BadInput,  // missing/corrupt/unreadable file, out-of-range value: exit 2
  NoDevice,  // no usable Vulkan device or display: exit 2
  Runtime,   // anything that went wrong while running: exit 1
};

struct Error {
  ErrorCode code = ErrorCode::Runtime;
  std::string message;  // one line, no trailing newline, names the file/value at fault
};

// Process exit code for an error: 2 for bad usage or input, 1 for runtime failures.
inline int exitCode(const Error& e) { return e.code == ErrorCode::Runtime ? 1 : 2; }

inline Error makeError(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : m_v(std::move(value)) {}             // NOLINT: implicit by design
  Result(Error error) : m_v(std::move(error)) {}         // NOLINT
  bool ok() const { return m_v.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { assert(ok() && "Result holds an error"); return std::get<0>(m_v); }
  const T& value() const& { assert(ok() && "Result holds an error"); return std::get<0>(m_v); }
  T&& value() && { assert(ok() && "Result holds an error"); return std::get<0>(std::move(m_v)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const Error& error() const { assert(!ok() && "Result holds a value"); return std::get<1>(m_v); }

 private:
  std::variant<T, Error> m_v;
};

template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : m_err(std::move(error)), m_ok(false) {}  // NOLINT
  bool ok() const { return m_ok; }
  explicit operator bool() const { return m_ok; }
  const Error& error() const { assert(!m_ok && "Result holds no error"); return m_err; }

 private:
  Error m_err;
  bool m_ok = true;
};

using Status = Result<void>;

}  // namespace saccade::core

// Propagates an error Result from the current function (which must return a Result).
#define SACCADE_TRY(expr)                       \
  do {                                          \
    auto saccadeTryResult_ = (expr);            \
    if (!saccadeTryResult_.ok()) return saccadeTryResult_.error(); \
  } while (0)
