// Writing files so that a killed process never leaves a half-written file that looks valid:
// the bytes go to "<path>.tmp.<pid>", are flushed to disk, then renamed over <path>.
#pragma once

#include <string>
#include <string_view>

namespace brhpo {

// Writes contents to path atomically. Throws brhpo::Error naming the file on any failure
// (the temporary file is removed then).
void WriteFileAtomically(const std::string& path, std::string_view contents);

// Reads a whole file. Throws brhpo::Error naming the file if it cannot be read.
std::string ReadWholeFile(const std::string& path);

}  // namespace brhpo
