/* OUT's family of files (private): their names, the lock and the clean-up of what killed
 * processes left. OUT is written as OUT.partial (store/partial.h) and renamed over OUT when
 * whole; beside it a process keeps files of its own, named by the suffixes below and its pid;
 * a resume's repair keeps a damaged file as OUT.partial.damaged[.<k>] (or OUT.damaged...).
 *
 * The lock: every process that writes OUT, its OUT.partial or its scratch and temporary files
 * (a batch, a study with maps, merge, salvage) first takes an exclusive flock(2) on OUT.lock,
 * and one that cannot refuses before it touches anything.
 *
 * The lock file is removed by its holder when it lets go; a process that opened the old file
 * just before checks, once it holds the lock, that the path still names the file it locked
 * (and starts again if not), so that two processes never both hold "the" lock. On NFS, Linux
 * emulates flock with POSIX record locks, which NFSv4 servers honour. */
#ifndef HYDROSHELL_FAMILY_H
#define HYDROSHELL_FAMILY_H

#include <stddef.h>

typedef struct hsi_lock hsi_lock;

/* Takes the lock of `out`; HS_EINVAL with a message (another process holds it: its pid) or
 * HS_ENOMEM. */
int hsi_lock_take(const char *out, hsi_lock **lock, char *msg, size_t msglen);
/* Removes the lock file and lets go (NULL allowed). */
void hsi_lock_release(hsi_lock *lock);

/* The members that stay: the results so far, and the name a repair keeps a damaged file under
 * (a number follows when one is there already). */
#define HSI_SUFFIX_PARTIAL ".partial"
#define HSI_SUFFIX_DAMAGED ".damaged"

/* The suffixes of the files a process makes beside OUT for itself (hsi_own_path adds its pid):
 * its scratch file, a new OUT or OUT.partial being written, salvage's repaired copy of its
 * input. hsi_lock_clean's table is where each is matched. */
#define HSI_SUFFIX_SCRATCH ".scratch"
#define HSI_SUFFIX_NEW ".new"
#define HSI_SUFFIX_COPY ".new.copy"

/* Removes, from the folder of `out`, what earlier processes on it left when they were killed:
 * scratch files (OUT.scratch, OUT.scratch.<pid>, OUT.scratch.<rank>.<pid>), unfinished new
 * files (OUT.partial.new.<pid>, OUT.new.<pid>) and salvage's copies (OUT.new.copy.<pid>).
 * Only with the lock held. */
void hsi_lock_clean(const char *out);

/* The names this process gives its own files: OUT + suffix + "." + pid (malloc'd). */
char *hsi_own_path(const char *out, const char *suffix);
/* A member's name: path + suffix (malloc'd; NULL when out of memory). */
char *hsi_family_path(const char *path, const char *suffix);

/* 1 if a and b name the same file (both existing): an output that is one of its inputs. */
int hsi_same_file(const char *a, const char *b);

#endif
