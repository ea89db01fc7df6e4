/* Small HDF5 helpers of the I/O layer (private). Each returns 0 or -1 unless it says otherwise;
 * the readers validate what they read (types, counts, sizes against the file's) before they
 * allocate, so that a damaged file gives a message, never a crash.
 *
 * Integrity: every file hydroshell creates uses the HDF5 1.8 format or later, whose metadata
 * (superblock, object headers with their attributes and compact data, B-trees, heaps of link
 * names) carries checksums HDF5 verifies on every read; numeric datasets of more than one value
 * are chunked with a Fletcher32 checksum; scalars are compact (inside their checksummed object
 * header). HDF5 allows no filter on variable-length strings, whose text lives in the global
 * heap without a checksum: the strings that matter carry a digest of their own (digest.h). */
#ifndef HYDROSHELL_H5UTIL_H
#define HYDROSHELL_H5UTIL_H

#include <hdf5.h>
#include <stddef.h>

#include "study/digest.h"

/* Variable-length UTF-8 strings, the type of every string hydroshell writes. */
hid_t hsi_h5_str_type(void);

/* A new file at path (which must not exist), in the checksummed format; link creation order
 * tracked (the order of runs) when `ordered`. Negative on failure (errno as the system left it). */
hid_t hsi_h5_create(const char *path, int ordered);
/* Opens path for reading or writing after checking it the way a user's error message needs:
 * it exists and is a regular file, no other process is writing it (HDF5 locks files it has
 * open for writing), it is an HDF5 file, and none of its global heap collections is one HDF5
 * would loop on forever (hsi_h5_heap_trap). Negative with "path: reason" in msg. */
hid_t hsi_h5_open(const char *path, int write, char *msg, size_t msglen);

/* HDF5 1.10 reads a global heap collection (where variable-length strings live, without a
 * checksum) in a loop that never ends when an object of index 0 has size 0, as a zeroed or
 * bit-flipped collection may, and copies an object whose size runs past the collection from
 * beyond its buffer. The byte offset of the first such collection in the file, or
 * -1 if none (every "GCOL" signature checked: the file is read once). With `fix`, each such
 * object is cut to what the collection holds, in place, so that HDF5 reads the rest and the
 * digests report what was lost (only ever on a private copy: hydroshell salvage). */
long long hsi_h5_heap_trap(const char *path, int fix);

/* The end-of-file address the superblock of path records (format versions 0 to 3, no user
 * block), or 0 if it is no HDF5 file or cannot be read: more than the file's size is a file
 * cut short, which HDF5 refuses to open. */
unsigned long long hsi_h5_recorded_eof(const char *path);
/* The superblock of the checksummed format (version 2 or 3) takes this many bytes at the
 * start of the file. */
#define HSI_H5_SUPERBLOCK 48
/* A damaged superblock of path (one HDF5 refuses: its checksum wrong), repaired into sb (the
 * file is only read): 1 where one flipped bit is found by the checksum, 2 where it is rebuilt
 * (version 2, no extension, the EOF at the file's size, the root group header where the
 * damaged superblock points or right after it, a new checksum), 0 where the superblock is sound
 * or cannot be repaired. Only a guess, for a private copy that HDF5 then verifies (every object
 * header it reads carries its own checksum). *eof receives the repaired EOF address. */
int hsi_h5_superblock_repair(const char *path, unsigned char sb[HSI_H5_SUPERBLOCK], unsigned long long *eof);
/* The superblock's version (0 or 1: the format before 1.8, with no checksum on any metadata;
 * hydroshell writes 2), or -1 if path is no HDF5 file (no user block) or cannot be read. */
int hsi_h5_superblock_version(const char *path);

/* HDF5 1.10 is not safe against a write that fails: H5Ocopy crashes in its error path when a
 * chunk cannot be written, and a flush cut short leaves a file whose recorded end lies past its
 * real one, which HDF5 then refuses to open. So before a change of file f, the `bytes` it may
 * add are allocated on disk past its allocated end: a full disk or a file-size limit fails here
 * (-1, errno ENOSPC, EFBIG, EDQUOT or EIO), before HDF5 has written anything. A file not on
 * HDF5's default driver, or on a filesystem that cannot allocate ahead, is left as it is (0). */
int hsi_h5_reserve(hid_t f, unsigned long long bytes);
/* Gives back what hsi_h5_reserve allocated and the change did not use: the file is cut to its
 * allocated end, as HDF5 itself cuts it when closing. Call after a successful flush. */
void hsi_h5_release(hid_t f);

/* Scalar attributes, replaced if they exist. */
int hsi_h5_attr_str(hid_t loc, const char *name, const char *value);
int hsi_h5_attr_double(hid_t loc, const char *name, double v);
int hsi_h5_attr_int(hid_t loc, const char *name, int v);
/* A scalar string attribute into out (truncated to len; "" when absent or unreadable: -1). */
int hsi_h5_read_attr_str(hid_t loc, const char *name, char *out, size_t len);
/* A scalar numeric attribute as a double (-1 when absent or not a scalar number). */
int hsi_h5_read_attr_double(hid_t loc, const char *name, double *v);

/* Datasets with a `units` attribute: of any numeric type and rank (data NULL: created only;
 * rank 0 compact, else chunked with Fletcher32), a scalar double or long, a vector of doubles. */
int hsi_h5_ds_write(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims, const void *data,
                    const char *units);
int hsi_h5_ds_double(hid_t loc, const char *name, double v, const char *units);
int hsi_h5_ds_long(hid_t loc, const char *name, long v, const char *units);
int hsi_h5_ds_vector(hid_t loc, const char *name, size_t n, const double *v, const char *units);
/* Creation properties of an extendable series: chunked; shuffled and deflated at level
 * `deflate` (1-9) unless it is 0; Fletcher32 last. */
hid_t hsi_h5_dcpl_series(int rank, const hsize_t *chunk, int deflate);

/* A 1-D string dataset (units "1") of names[0..n), with a `digest` attribute over them, and
 * reading one back: a malloc'd array of *n malloc'd strings (NULL when absent, unreadable,
 * implausibly long for the file, or not matching its digest), freed by hsi_h5_free_names. */
int hsi_h5_write_names(hid_t loc, const char *name, const char *const *names, size_t n);
char **hsi_h5_read_names(hid_t loc, const char *name, size_t *n);
void hsi_h5_free_names(char **v, size_t n);
/* 1 if every heap reference of dataset d (a variable-length string dataset; any other is
 * sound) names an object its global heap collection holds: HDF5 1.10 follows a damaged one to
 * a wild pointer, so a string dataset whose data carries no checksum (contiguous, chunked) is
 * checked so before it is read. */
int hsi_h5_strings_sound(hid_t d);
/* Dimension scales, so that netCDF-4 readers (xarray's h5netcdf and netcdf4 engines) name every
 * dimension: an existing dataset made a scale of its own name; a new index 0..n-1 (long, units
 * "1") where a dimension has no coordinate of its own, made a scale or not (a run's, in its
 * scratch file: hsi_output_scales makes it one where it is stored); the scale attached to dimension
 * dim of dataset ds; or to dimension dim of every other dataset of g whose extent there equals
 * the scale's. Each does nothing where a dataset is absent; 0 or -1. */
int hsi_h5_make_scale(hid_t g, const char *name);
int hsi_h5_index(hid_t g, const char *name, size_t n);
int hsi_h5_index_scale(hid_t g, const char *name, size_t n);
int hsi_h5_attach(hid_t g, const char *ds, const char *scale, unsigned dim);
int hsi_h5_attach_all(hid_t g, const char *scale, unsigned dim);

/* A dataset of one number as a double, and the last number of a 1-D dataset; NaN where g < 0,
 * the dataset is absent or not of that shape. */
double hsi_h5_scalar(hid_t g, const char *name);
double hsi_h5_last(hid_t g, const char *name);

/* A scalar string dataset, malloc'd into *out. */
int hsi_h5_read_text(hid_t loc, const char *name, char **out);

/* Reads every attribute and every dataset (all of its data, in bounded pieces) of the object
 * `loc` and everything below it: HDF5 verifies each checksum on the way. 0, or -1 with the
 * path of the first object that cannot be read in what (relative to loc). */
int hsi_h5_verify(hid_t loc, char *what, size_t wlen);
/* Dataset d's shape and values into dg, read in pieces as hsi_h5_verify reads them (a shape
 * beyond what the file can hold is refused, -1); values that hold pointers (variable-length
 * strings) leave only the shape. */
int hsi_h5_digest_data(hid_t d, hsi_digest *dg);

/* HS_EINVAL with "path: what: <the system's reason>" when errno names one a user can act on
 * (a full disk, a missing folder, a permission, another process's lock), else
 * "path: what (HDF5 error)". */
int hsi_h5_fail(char *msg, size_t msglen, const char *what, const char *path);

#endif
