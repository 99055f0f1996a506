// Writing files so that a killed process never leaves a half-written file that looks valid:
// the bytes go to "<path>.tmp.<pid>", are flushed to disk, then renamed over <path>.
#pragma once

#include <string>
#include <string_view>

namespace brhpo {

// Writes contents to path atomically. Throws brhpo::Error naming the file on any failure
// (the temporary file is removed then).
// Fault injection for the kill tests: with the environment variable BRHPO_TEST_SLOW_WRITE_MS=N
// (0 to 10000) set, the write pauses N ms halfway, so that a test can kill the process in the
// middle of a checkpoint write on any machine, however fast its disk. Unset: no pause.
void WriteFileAtomically(const std::string& path, std::string_view contents);

// Reads a whole file. Throws brhpo::Error naming the file if it cannot be read.
std::string ReadWholeFile(const std::string& path);

}  // namespace brhpo
