#include "h5util.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/error.h"

hid_t hsi_h5_str_type(void)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0) return t;
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    return t;
}

int hsi_h5_attr_str(hid_t loc, const char *name, const char *value)
{
    if (H5Aexists(loc, name) > 0 && H5Adelete(loc, name) < 0) return -1;
    hid_t t = hsi_h5_str_type(), sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    int s = a < 0 ? -1 : H5Awrite(a, t, &value) < 0 ? -1 : 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
    return s;
}

int hsi_h5_attr_double(hid_t loc, const char *name, double v)
{
    if (H5Aexists(loc, name) > 0 && H5Adelete(loc, name) < 0) return -1;
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT);
    int s = a < 0 ? -1 : H5Awrite(a, H5T_NATIVE_DOUBLE, &v) < 0 ? -1 : 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    return s;
}

int hsi_h5_read_attr_str(hid_t loc, const char *name, char *out, size_t len)
{
    out[0] = '\0';
    if (H5Aexists(loc, name) <= 0) return -1;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT), t = hsi_h5_str_type();
    char *v = NULL;
    int s = a < 0 ? -1 : H5Aread(a, t, &v) < 0 ? -1 : 0;
    if (!s && v) snprintf(out, len, "%s", v);
    if (v) H5free_memory(v);
    if (a >= 0) H5Aclose(a);
    H5Tclose(t);
    return s;
}

int hsi_h5_read_attr_double(hid_t loc, const char *name, double *v)
{
    if (H5Aexists(loc, name) <= 0) return -1;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    if (a < 0) return -1;
    hid_t sp = H5Aget_space(a), t = H5Aget_type(a);
    int s = sp < 0 || t < 0 || H5Sget_simple_extent_npoints(sp) != 1 ||
            (H5Tget_class(t) != H5T_FLOAT && H5Tget_class(t) != H5T_INTEGER) ||
            H5Aread(a, H5T_NATIVE_DOUBLE, v) < 0;
    if (t >= 0) H5Tclose(t);
    if (sp >= 0) H5Sclose(sp);
    H5Aclose(a);
    return s ? -1 : 0;
}

int hsi_h5_ds_write(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims,
                    const void *data, const char *units)
{
    hid_t sp = rank ? H5Screate_simple(rank, dims, NULL) : H5Screate(H5S_SCALAR);
    hid_t d = H5Dcreate2(loc, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int s = d < 0 ? -1 : 0;
    if (!s && data && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) s = -1;
    if (!s && hsi_h5_attr_str(d, "units", units)) s = -1;
    if (d >= 0) H5Dclose(d);
    H5Sclose(sp);
    return s;
}

int hsi_h5_ds_double(hid_t loc, const char *name, double v, const char *units)
{
    return hsi_h5_ds_write(loc, name, H5T_NATIVE_DOUBLE, 0, NULL, &v, units);
}

int hsi_h5_ds_long(hid_t loc, const char *name, long v, const char *units)
{
    return hsi_h5_ds_write(loc, name, H5T_NATIVE_LONG, 0, NULL, &v, units);
}

int hsi_h5_ds_vector(hid_t loc, const char *name, size_t n, const double *v, const char *units)
{
    const hsize_t dims[1] = {n};
    return hsi_h5_ds_write(loc, name, H5T_NATIVE_DOUBLE, 1, dims, v, units);
}

int hsi_h5_write_names(hid_t loc, const char *name, const char *const *names, size_t n)
{
    hid_t t = hsi_h5_str_type();
    const hsize_t dims[1] = {n};
    hid_t sp = H5Screate_simple(1, dims, NULL);
    hid_t d = H5Dcreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int s = d < 0 || (n > 0 && H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, names) < 0) ||
            hsi_h5_attr_str(d, "units", "1");
    if (d >= 0) H5Dclose(d);
    H5Sclose(sp);
    H5Tclose(t);
    return s ? -1 : 0;
}

char **hsi_h5_read_names(hid_t loc, const char *name, size_t *n)
{
    *n = 0;
    if (H5Lexists(loc, name, H5P_DEFAULT) <= 0) return NULL;
    hid_t d = H5Dopen2(loc, name, H5P_DEFAULT);
    if (d < 0) return NULL;
    hid_t sp = H5Dget_space(d), ft = H5Dget_type(d), t = hsi_h5_str_type();
    const hssize_t m = sp < 0 ? -1 : H5Sget_simple_extent_npoints(sp);
    /* a 1-D variable-length string dataset of a plausible size, or nothing */
    const int ok = m >= 0 && sp >= 0 && H5Sget_simple_extent_ndims(sp) == 1 && ft >= 0 &&
                   H5Tget_class(ft) == H5T_STRING && H5Tis_variable_str(ft) > 0 && (size_t)m < ((size_t)1 << 26);
    char **raw = ok ? calloc((size_t)m + 1, sizeof *raw) : NULL;
    char **v = ok ? calloc((size_t)m + 1, sizeof *v) : NULL;
    int s = raw == NULL || v == NULL || (m > 0 && H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw) < 0);
    for (hssize_t i = 0; !s && i < m; i++) s = raw[i] == NULL || (v[i] = strdup(raw[i])) == NULL;
    for (hssize_t i = 0; raw && i < m; i++)
        if (raw[i]) H5free_memory(raw[i]);
    free(raw);
    if (s) {
        hsi_h5_free_names(v, (size_t)(m > 0 ? m : 0));
        v = NULL;
    } else {
        *n = (size_t)m;
    }
    H5Tclose(t);
    if (ft >= 0) H5Tclose(ft);
    if (sp >= 0) H5Sclose(sp);
    H5Dclose(d);
    return v;
}

void hsi_h5_free_names(char **v, size_t n)
{
    for (size_t i = 0; v && i < n; i++) free(v[i]);
    free(v);
}

int hsi_h5_read_text(hid_t loc, const char *name, char **out)
{
    *out = NULL;
    if (H5Lexists(loc, name, H5P_DEFAULT) <= 0) return -1;
    hid_t d = H5Dopen2(loc, name, H5P_DEFAULT);
    if (d < 0) return -1;
    hid_t sp = H5Dget_space(d), ft = H5Dget_type(d), t = hsi_h5_str_type();
    char *v = NULL;
    const int s = sp < 0 || ft < 0 || H5Sget_simple_extent_npoints(sp) != 1 || H5Tget_class(ft) != H5T_STRING ||
                  H5Tis_variable_str(ft) <= 0 || H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) < 0 || v == NULL;
    if (!s) *out = strdup(v);
    if (v) H5free_memory(v);
    H5Tclose(t);
    if (ft >= 0) H5Tclose(ft);
    if (sp >= 0) H5Sclose(sp);
    H5Dclose(d);
    return *out ? 0 : -1;
}

int hsi_h5_fail(char *msg, size_t msglen, const char *what, const char *path)
{
    const int e = errno;
    if (e == ENOSPC || e == EFBIG || e == EDQUOT || e == EACCES || e == EROFS || e == ENOENT)
        return hs_error(msg, msglen, HS_EINVAL, "%s: %s: %s", path, what, strerror(e));
    return hs_error(msg, msglen, HS_EINVAL, "%s: %s (HDF5 error)", path, what);
}
