#pragma once
// 16-bit PCM mono RIFF/WAVE files: the shot's sound track.
#include "anim/speech/speech.h"

#include <filesystem>

namespace mien::anim {

// Writes a 44-byte-header WAV to a temporary beside `file`, then renames it over `file` (write_file_atomically),
// so a reader never sees half a file. Throws std::runtime_error naming the file on failure.
void write_wav(const Utterance& audio, const std::filesystem::path& file);

// Reads back a 16-bit PCM mono WAV (the format write_wav writes; other chunks are skipped).
// Throws std::runtime_error naming the file for anything else. phonemes is empty.
Utterance read_wav(const std::filesystem::path& file);

}  // namespace mien::anim
