// SPDX-License-Identifier: MIT
// EXPECT_THROW_MSG: expects a statement to throw E (or a type derived from it)
// with exactly the message `msg`, so error messages are compared verbatim; gmock's
// ThrowsMessage matcher does the work.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#define EXPECT_THROW_MSG(stmt, E, msg) \
  EXPECT_THAT([&] { stmt; }, ::testing::ThrowsMessage<E>(::testing::StrEq(msg)))
