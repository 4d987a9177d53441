#include "decoder_memory.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <string>

namespace ltmc::bench {
namespace {

struct Request {
  int32_t decoder;
  uint64_t size;
};
struct Reply {
  int64_t max_rss_kib;
  int32_t wait_status;
  int32_t fork_failed;
};

bool read_all(int fd, void* data, size_t size) {
  auto* p = static_cast<uint8_t*>(data);
  while (size > 0) {
    ssize_t got = read(fd, p, size);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    p += got, size -= size_t(got);
  }
  return true;
}

bool write_all(int fd, const void* data, size_t size) {
  auto* p = static_cast<const uint8_t*>(data);
  while (size > 0) {
    ssize_t put = write(fd, p, size);
    if (put < 0 && errno == EINTR) continue;
    if (put <= 0) return false;
    p += put, size -= size_t(put);
  }
  return true;
}

}  // namespace

DecoderMemoryProbe::DecoderMemoryProbe(std::vector<DecodeOnly> decoders) : decoders_(std::move(decoders)) {
  int request[2], reply[2];
  if (pipe(request) != 0) throw std::runtime_error("decoder memory probe: pipe failed");
  if (pipe(reply) != 0) {
    close(request[0]), close(request[1]);
    throw std::runtime_error("decoder memory probe: pipe failed");
  }
  // A child that dies before reading its bytes must not kill the bench with SIGPIPE.
  signal(SIGPIPE, SIG_IGN);
  helper_ = fork();
  if (helper_ < 0) throw std::runtime_error("decoder memory probe: fork failed");
  if (helper_ == 0) {
    close(request[1]), close(reply[0]);
    serve(request[0], reply[1]);
    _exit(0);
  }
  close(request[0]), close(reply[1]);
  request_fd_ = request[1], reply_fd_ = reply[0];
}

DecoderMemoryProbe::~DecoderMemoryProbe() {
  if (request_fd_ >= 0) close(request_fd_);  // the helper sees the end of its requests and exits
  if (reply_fd_ >= 0) close(reply_fd_);
  if (helper_ > 0) waitpid(helper_, nullptr, 0);
}

// The helper: one child per request. Only the child reads the coded bytes, so the helper stays
// as small as it was forked.
void DecoderMemoryProbe::serve(int request_fd, int reply_fd) {
  Request request;
  while (read_all(request_fd, &request, sizeof request)) {
    Reply reply{0, 0, 0};
    pid_t child = fork();
    if (child == 0) {
      std::vector<uint8_t> coded(request.size);
      if (!read_all(request_fd, coded.data(), coded.size())) _exit(2);
      bool ok = request.decoder < 0 ||
                (size_t(request.decoder) < decoders_.size() && decoders_[size_t(request.decoder)](coded));
      _exit(ok ? 0 : 1);
    }
    if (child < 0) {
      reply.fork_failed = 1;
    } else {
      struct rusage usage {};
      int status = 0;
      while (wait4(child, &status, 0, &usage) < 0 && errno == EINTR) {
      }
      reply.max_rss_kib = usage.ru_maxrss;
      reply.wait_status = status;
    }
    if (!write_all(reply_fd, &reply, sizeof reply)) return;
    if (child < 0) return;  // its bytes are still in the pipe: the requests are out of step
  }
}

long DecoderMemoryProbe::peak_kib(int decoder, const std::vector<uint8_t>& coded) {
  if (request_fd_ < 0) throw std::runtime_error("decoder memory probe: the helper is gone");
  Request request{decoder, coded.size()};
  Reply reply;
  bool sent = write_all(request_fd_, &request, sizeof request) && write_all(request_fd_, coded.data(), coded.size());
  if (!read_all(reply_fd_, &reply, sizeof reply) || !sent || reply.fork_failed) {
    close(request_fd_), close(reply_fd_);
    request_fd_ = reply_fd_ = -1;
    throw std::runtime_error("decoder memory probe: the measuring process failed");
  }
  if (!WIFEXITED(reply.wait_status) || WEXITSTATUS(reply.wait_status) != 0)
    throw std::runtime_error("decoder memory probe: the decoding process failed (status " +
                             std::to_string(reply.wait_status) + ")");
  return long(reply.max_rss_kib);
}

}  // namespace ltmc::bench
