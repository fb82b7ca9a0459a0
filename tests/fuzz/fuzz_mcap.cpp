// libFuzzer: an MCAP file (`peral play`, `peral map` read any writer's file) through TopicReader:
// records, chunks, summary and footer, then each CDR payload decoded to its PERAL type. Besides
// ASan / UBSan, checks the reader's contract: it ends in Complete, Truncated or Error (never
// still Reading), counts exactly the messages it returned, and every message's channel is known.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "peral/recording/topic_reader.hpp"

using peral::recording::McapReadStatus;
using peral::recording::TopicMessage;
using peral::recording::TopicReader;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The reader takes a path: the input as an in-memory file, opened through /proc.
  const int fd = ::memfd_create("fuzz.mcap", 0);
  if (fd < 0) std::abort();
  for (std::size_t done = 0; done < size;) {
    const auto n = ::write(fd, data + done, size - done);
    if (n <= 0) std::abort();
    done += static_cast<std::size_t>(n);
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  TopicReader r;
  std::string error;
  if (r.open(path, &error)) {
    TopicMessage m;
    std::uint64_t n = 0;
    while (r.next(m)) {
      ++n;
      if (m.type && m.msg && !m.type->ops) std::abort();
    }
    const auto& s = r.status();
    if (s.state == McapReadStatus::State::Reading || s.messages != n) std::abort();
    if (s.state != McapReadStatus::State::Complete && s.error.empty()) std::abort();
    if (r.undecodable() > n) std::abort();
  } else if (error.empty()) {
    std::abort();
  }
  ::close(fd);
  return 0;
}
