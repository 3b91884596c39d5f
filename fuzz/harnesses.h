#pragma once
// the fuzz harnesses' bodies (issue 15): one function per reader of outside input, each taking
// the bytes of a file. Bad input must come back as an InputError (exit 2 at the command line);
// anything else that escapes (another exception, a crash, a hang) is a bug. The libFuzzer
// programs (fuzz_*.cpp, built with -DTACKSIM_FUZZ=ON and clang) call them, and so does the test
// suite for every file of fuzz/corpus/ (tests/fuzz/corpus_test.cpp), so that every crash once
// found stays fixed in the ordinary build.

#include <cstddef>
#include <cstdint>

namespace tacksim::fuzz {

/// A scene file: leading lines "#set KEY=VALUE" are --set overrides (YAML comments otherwise);
/// it resolves against scenes/ (the search path allows nothing else), and a scene that loads is
/// hashed, written back, given its maze and a short training, and sailed for a tenth of a second.
void Scene(const uint8_t* data, size_t size);

/// A motion-capture log: the first byte picks the format (auto, motive, vicon, plain), the rest
/// is the file; it is imported and cleaned, and read as a servo log too.
void Log(const uint8_t* data, size_t size);

/// A Q-table file, read for scenario 3's maze.
void QTable(const uint8_t* data, size_t size);

/// A batch's runs.csv.
void RunsCsv(const uint8_t* data, size_t size);

/// A validation campaign's manifest, resolved against examples/data/ (its scenes loaded, its
/// transforms read; nothing replayed).
void Manifest(const uint8_t* data, size_t size);

/// A command line: the input split at NUL bytes into at most 64 arguments after "tacksim", parsed
/// by the command's own parser with every flag check; nothing runs. A parse error is bad input.
void CommandLine(const uint8_t* data, size_t size);

/// A message to tacksim serve's lock-step server: decoded (a ProtocolError is bad input) and,
/// when it decodes, answered by one session that lives across inputs (steps of more than 1 s of
/// sim time are only decoded, to keep the inputs fast). Whatever the bytes, the answer is one
/// JSON object.
void LiveMessage(const uint8_t* data, size_t size);

/// Runs `f` on the bytes, aborting on anything but an InputError (what libFuzzer reports).
void Guard(void (*f)(const uint8_t*, size_t), const uint8_t* data, size_t size);

}  // namespace tacksim::fuzz
