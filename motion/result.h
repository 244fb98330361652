// Result<T>: a value or an Error, for bad input that is an expected outcome. Broken invariants are asserts.
#pragma once

#include <cassert>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace mw {

// What kind of failure an Error is, for a caller that answers some kinds differently (the command adds its advice
// to a refusal it can lift with a flag) without reading the message.
// Set where the error arises; a caller that adds context keeps the kind (with_context).
enum class ErrorKind {
  Failed,        // anything else: the program's or the system's failure, not the request's
  Referenced,    // refused because other rows refer to what would change or go (delete, re-segmenting)
  MissingInput,  // a file the reader needs was not found (an AMC's ASF)
  NotFound,      // what was asked for (a take, clip, body, composition by id or name) is not there
  Invalid,       // the request or its input is malformed or outside its limits
  Conflict,      // the request is well formed but clashes with what is there (a name taken, a stale edit)
  Forbidden,     // the caller may not do this
  NoSpace,       // the disk (or the file's size limit) is full: SQLite's SQLITE_FULL
};

struct Error {
  std::string message;
  ErrorKind kind = ErrorKind::Failed;
};

// The error with `prefix` before its message ("take:3: " + message), its kind kept.
inline Error with_context(std::string_view prefix, const Error& error) {
  return Error{std::string(prefix) + error.message, error.kind};
}

// "file:line:column: what" as compilers print it; line and column are 1-based, 0 leaves them out.
Error parse_error(std::string_view file, int line, int column, std::string_view what);

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::in_place_index<0>, std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : state_(std::in_place_index<1>, std::move(error)) {}  // NOLINT

  bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & {
    assert(ok());
    return std::get<0>(state_);
  }
  const T& value() const& {
    assert(ok());
    return std::get<0>(state_);
  }
  T&& value() && {
    assert(ok());
    return std::get<0>(std::move(state_));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const {
    assert(!ok());
    return std::get<1>(state_);
  }

 private:
  std::variant<T, Error> state_;
};

template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT
  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const {
    assert(!ok_);
    return error_;
  }

 private:
  Error error_;
  bool ok_ = true;
};

using Status = Result<void>;

}  // namespace mw

// Error propagation, one spelling for the whole library:
//   MW_TRY(status_or_result);                 returns its error from the enclosing function, if any
//   MW_ASSIGN_OR_RETURN(auto x, result_expr); declares (or assigns) x from the value, or returns the error
#define MW_TRY(expression)                                     \
  do {                                                         \
    if (auto mw_try_result_ = (expression); !mw_try_result_) { \
      return mw_try_result_.error();                           \
    }                                                          \
  } while (0)
#define MW_RESULT_CONCAT_INNER_(a, b) a##b
#define MW_RESULT_CONCAT_(a, b) MW_RESULT_CONCAT_INNER_(a, b)
#define MW_ASSIGN_OR_RETURN_IMPL_(temporary, lhs, expression) \
  auto temporary = (expression);                              \
  if (!temporary) return temporary.error();                   \
  lhs = std::move(*temporary)
#define MW_ASSIGN_OR_RETURN(lhs, expression) \
  MW_ASSIGN_OR_RETURN_IMPL_(MW_RESULT_CONCAT_(mw_assign_result_, __LINE__), lhs, expression)
