// SPDX-License-Identifier: MIT
// EXPECT_THROW_MSG: expects a statement to throw exactly type E with exactly
// message msg, so error messages are compared verbatim.
#pragma once

#include <gtest/gtest.h>

#include <string>

#define EXPECT_THROW_MSG(stmt, E, msg)             \
  do {                                             \
    try {                                          \
      stmt;                                        \
      ADD_FAILURE() << "no exception from " #stmt; \
    } catch (const E& e) {                         \
      EXPECT_EQ(std::string(e.what()), msg);       \
    }                                              \
  } while (false)
