#pragma once
// `--shard i/n` of datagen, reproduce, trials and adopt: this run does the items i, i + n,
// i + 2n, … of the whole (instances, runs, trials).
#include <string>

namespace pinnpc {

struct Shard {
  int index = 0, count = 1;
};
// Throws InputError("", "--shard", "expected i/n with 0 <= i < n, got '…'").
Shard parse_shard(const std::string& text);

}  // namespace pinnpc
