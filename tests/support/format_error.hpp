#pragma once
// The assertion every bad-input test makes: f throws facet::FormatError whose message names the
// file and contains the expected location or phrase.
#include <gtest/gtest.h>

#include <string>

#include "facet/core/error.hpp"

namespace facet::testing {

template <typename F>
void ExpectFormatError(F&& f, const std::string& file, const std::string& where = "") {
  try {
    f();
    ADD_FAILURE() << "no FormatError (expected one naming " << file << " " << where << ")";
  } catch (const FormatError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find(where), std::string::npos) << "expected '" << where << "' in: " << what;
  }
}

}  // namespace facet::testing
