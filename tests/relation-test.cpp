#include "araplus/relation.h"
#include <gtest/gtest.h>
using namespace araplus;
TEST(Relation, Placeholder) { EXPECT_EQ(Relation(Atom::b).inverse(), Relation(Atom::bi)); }
