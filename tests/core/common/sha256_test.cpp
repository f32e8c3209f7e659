// SPDX-License-Identifier: Apache-2.0
// SHA-256 against the FIPS 180-2 test vectors, incremental and in one piece.
#include "common/sha256.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace ldem {
namespace {

TEST(Sha256, MatchesTheFipsVectors) {
  EXPECT_EQ(to_hex(sha256("")), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(to_hex(sha256("abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(to_hex(sha256("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, IncrementalUpdatesGiveTheOnePieceDigestAndThenStartAfresh) {
  // A million 'a's (FIPS 180-2 B.3) in uneven pieces.
  const std::string block(1000, 'a');
  Sha256 h;
  std::size_t given = 0;
  for (std::size_t piece = 1; given < 1000000; piece = piece * 7 % 997 + 1) {
    const std::size_t n = std::min(piece, 1000000 - given);
    h.update(block.data(), n);
    given += n;
  }
  EXPECT_EQ(to_hex(h.finish()), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  h.update("abc", 3);
  EXPECT_EQ(h.finish(), sha256("abc"));
}

}  // namespace
}  // namespace ldem
