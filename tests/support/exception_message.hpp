#pragma once
// The message of the exception of type Error that `call` throws, for asserting on error texts:
// "wrong exception type: ..." for another std::exception, "no exception" when none is thrown.
#include <exception>
#include <string>

namespace test_support {

template <class Error, class Call>
std::string message_of(Call&& call) {
  try {
    call();
  } catch (const Error& error) {
    return error.what();
  } catch (const std::exception& other) {
    return std::string("wrong exception type: ") + other.what();
  }
  return "no exception";
}

}  // namespace test_support
