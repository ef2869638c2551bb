/* A fault injector for the tests, loaded with LD_PRELOAD: write() to a file whose path contains
 * SKIPFRAME_FAIL_WRITE_PATH fails with ENOSPC (a full disk) once SKIPFRAME_FAIL_WRITE_AFTER such
 * writes have succeeded, for as long as the file named by SKIPFRAME_FAIL_WRITE_UNTIL does not
 * exist (unset: for good). With SKIPFRAME_COUNT_WRITES_TO, the number of matching writes so far is
 * written to that file after each one, so a test can learn how many writes a step takes. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static ssize_t (*real_write)(int, const void*, size_t);
static long matching_writes;

static int fd_matches(int fd, const char* pattern) {
  char link[64], target[4096];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, target, sizeof target - 1);
  if (n <= 0) return 0;
  target[n] = '\0';
  return strstr(target, pattern) != NULL;
}

static void record_count(const char* file) {
  char text[32];
  const int length = snprintf(text, sizeof text, "%ld\n", matching_writes);
  const int fd = open(file, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return;
  if (real_write(fd, text, (size_t)length) < 0) { /* best effort */ }
  close(fd);
}

ssize_t write(int fd, const void* data, size_t bytes) {
  if (real_write == NULL) real_write = (ssize_t(*)(int, const void*, size_t))dlsym(RTLD_NEXT, "write");
  const char* pattern = getenv("SKIPFRAME_FAIL_WRITE_PATH");
  if (pattern == NULL || fd <= 2 || !fd_matches(fd, pattern)) return real_write(fd, data, bytes);
  const char* after = getenv("SKIPFRAME_FAIL_WRITE_AFTER");
  const char* until = getenv("SKIPFRAME_FAIL_WRITE_UNTIL");
  const char* count_file = getenv("SKIPFRAME_COUNT_WRITES_TO");
  struct stat info;
  const int space_returned = until != NULL && stat(until, &info) == 0;
  if (after != NULL && matching_writes >= atol(after) && !space_returned) {
    errno = ENOSPC;
    return -1;
  }
  ++matching_writes;
  const ssize_t written = real_write(fd, data, bytes);
  if (count_file != NULL) record_count(count_file);
  return written;
}
