// The long degenerate soak run: `degenerate_soak COUNT [FIRST_SEED [CLASS_MASK]]` plans and
// verifies COUNT structured degenerate scenes in process, prints progress every 10,000 seeds and
// every failure (with the command that reproduces it), and exits 1 when any seed failed or took
// over 10 s of processor time. A crash stops the run with the last progress line naming the
// range it was in.
#include "soak.hpp"

#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  const unsigned long long count = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 100000;
  const unsigned long long first = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  // A class mask as degenerate_fuzzer reads it (bit k: class k), to replay a fuzzer's input.
  const auto mask = static_cast<std::uint32_t>(argc > 3 ? std::strtoul(argv[3], nullptr, 0) : 0);
  if (const char* dump = std::getenv("NANOPLAN_SOAK_DUMP")) {  // the first scene as JSON, to study
    const auto classes = nanoplan::soak::classes_of(mask);
    nanoplan::io::write_text_file_atomically(
        dump,
        nanoplan::io::write_scene(classes.empty() ? nanoplan::degenerate_scene(first)
                                                  : nanoplan::degenerate_scene(first, classes)));
    return 0;
  }
  unsigned long long failed = 0, rejected = 0, slow = 0;
  double total_ms = 0, worst_ms = 0;
  for (unsigned long long k = 0; k < count; ++k) {
    const unsigned long long seed = first + k;
    // Counts on stderr (unbuffered), so a run stopped early still says how far it got clean.
    if (k % 10000 == 0)
      std::fprintf(stderr,
                   "degenerate_soak: seeds %llu.. (%llu failed, %llu over 10 s, slowest %.0f ms "
                   "processor so far)\n",
                   seed, failed, slow, worst_ms);
    const auto o = nanoplan::soak::run_seed(seed, mask);
    rejected += o.rejected;
    total_ms += o.ms;
    worst_ms = std::max(worst_ms, o.cpu_ms);
    if (o.cpu_ms > 10000) {
      ++slow;
      std::printf("seed %llu: %.0f ms processor, %.0f ms wall (over 10 s)\n", seed, o.cpu_ms, o.ms);
      std::fflush(stdout);
    }
    if (!o.problem.empty()) {
      ++failed;
      std::printf("seed %llu: %s (nanoplan generate --layout degenerate --seed %llu)\n", seed,
                  o.problem.c_str(), seed);
      std::fflush(stdout);
    }
  }
  std::printf(
      "%llu seeds from %llu: %llu failed, %llu rejected by the reader, %llu over 10 s; "
      "planning %.1f s wall in all, slowest %.0f ms processor\n",
      count, first, failed, rejected, slow, total_ms / 1000, worst_ms);
  return failed || slow ? 1 : 0;
}
