// The enum name tables of core/enum_names.h: both directions, aliases and the error message.
#include <gtest/gtest.h>

#include "core/enum_names.h"
#include "tests/expect_error.h"

namespace voxgrasp {
namespace {

enum class Fruit { kApple, kPear, kPlum };
constexpr EnumName<Fruit> kFruitNames[] = {
    {Fruit::kApple, "apple"}, {Fruit::kPear, "pear"}, {Fruit::kPlum, "plum"}, {Fruit::kPlum, "prune"}};

TEST(EnumNames, NamesAndValuesRoundTripAndAliasesReadAsTheirValue) {
  for (Fruit f : {Fruit::kApple, Fruit::kPear, Fruit::kPlum})
    EXPECT_EQ(enum_from_name(enum_name(f, kFruitNames), kFruitNames, "fruit"), f);
  EXPECT_STREQ(enum_name(Fruit::kPlum, kFruitNames), "plum");  // the first name listed
  EXPECT_EQ(enum_from_name("prune", kFruitNames, "fruit"), Fruit::kPlum);
  EXPECT_STREQ(enum_name(static_cast<Fruit>(7), kFruitNames), "?");
}

TEST(EnumNames, AnUnknownNameFailsListingEveryName) {
  EXPECT_EQ(test::error_message_of([] { enum_from_name("kiwi", kFruitNames, "menu: unknown fruit"); }),
            "menu: unknown fruit 'kiwi' (expected apple, pear, plum or prune)");
  constexpr EnumName<Fruit> kOne[] = {{Fruit::kApple, "apple"}};
  EXPECT_EQ(enum_names_list(kOne), "apple");
  EXPECT_EQ(test::error_message_of([] { enum_from_name("", kFruitNames, "fruit"); }),
            "fruit '' (expected apple, pear, plum or prune)");
}

}  // namespace
}  // namespace voxgrasp
