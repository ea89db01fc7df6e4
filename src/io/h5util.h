/* Small HDF5 helpers of the I/O layer (private). Each returns 0 or -1 unless it says otherwise;
 * the readers validate what they read (types, counts) before they allocate. */
#ifndef HYDROSHELL_H5UTIL_H
#define HYDROSHELL_H5UTIL_H

#include <hdf5.h>
#include <stddef.h>

/* Variable-length UTF-8 strings, the type of every string hydroshell writes. */
hid_t hsi_h5_str_type(void);

/* Scalar attributes, replaced if they exist. */
int hsi_h5_attr_str(hid_t loc, const char *name, const char *value);
int hsi_h5_attr_double(hid_t loc, const char *name, double v);
/* A string attribute into out (truncated to len; "" when absent or unreadable: -1). */
int hsi_h5_read_attr_str(hid_t loc, const char *name, char *out, size_t len);
/* A scalar numeric attribute as a double (-1 when absent or not a scalar number). */
int hsi_h5_read_attr_double(hid_t loc, const char *name, double *v);

/* Datasets with a `units` attribute: of any type and rank (data NULL: created only), a
 * scalar double or long, a vector of doubles. */
int hsi_h5_ds_write(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims,
                    const void *data, const char *units);
int hsi_h5_ds_double(hid_t loc, const char *name, double v, const char *units);
int hsi_h5_ds_long(hid_t loc, const char *name, long v, const char *units);
int hsi_h5_ds_vector(hid_t loc, const char *name, size_t n, const double *v, const char *units);

/* A 1-D string dataset (units "1") of names[0..n), and reading one back: a malloc'd array
 * of *n malloc'd strings (NULL when absent or unreadable), freed by hsi_h5_free_names. */
int hsi_h5_write_names(hid_t loc, const char *name, const char *const *names, size_t n);
char **hsi_h5_read_names(hid_t loc, const char *name, size_t *n);
void hsi_h5_free_names(char **v, size_t n);
/* A scalar string dataset, malloc'd into *out. */
int hsi_h5_read_text(hid_t loc, const char *name, char **out);

/* HS_EINVAL with "path: what: <the system's reason>" when errno names one a user can act on
 * (a full disk, a missing folder, a permission), else "path: what (HDF5 error)". */
int hsi_h5_fail(char *msg, size_t msglen, const char *what, const char *path);

#endif
