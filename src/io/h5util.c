#include "h5util.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "digest.h"
#include "hydroshell/error.h"

/* Reads are done in pieces of at most this many bytes: a long series need not fit in memory. */
#define PIECE ((size_t)8 << 20)

hid_t hsi_h5_str_type(void)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0) return t;
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    return t;
}

hid_t hsi_h5_create(const char *path, int ordered)
{
    hid_t fcpl = H5Pcreate(H5P_FILE_CREATE), fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (ordered) H5Pset_link_creation_order(fcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
    /* the 1.8 format's metadata checksums; a 1.10-only low bound would add the superblock's
     * "open for writing" flag, which a killed batch would leave set (h5clear to open again) */
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    errno = 0;
    const hid_t f = H5Fcreate(path, H5F_ACC_EXCL, fcpl, fapl);
    H5Pclose(fapl);
    H5Pclose(fcpl);
    return f;
}

hid_t hsi_h5_open(const char *path, int write, char *msg, size_t msglen)
{
    const int fd = open(path, (write ? O_RDWR : O_RDONLY) | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) {
        hs_error(msg, msglen, HS_EINVAL, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    struct stat sb;
    const int regular = fstat(fd, &sb) == 0 && S_ISREG(sb.st_mode);
    /* HDF5 locks what it opens (exclusively for writing): probing the lock ourselves turns its
     * bare "HDF5 error" into the reason */
    const int busy = regular && flock(fd, (write ? LOCK_EX : LOCK_SH) | LOCK_NB) != 0 && errno == EWOULDBLOCK;
    close(fd);
    if (!regular) {
        hs_error(msg, msglen, HS_EINVAL, "%s: not a regular file", path);
        return -1;
    }
    if (busy) {
        hs_error(msg, msglen, HS_EINVAL, "%s: open for writing by another process (a batch still running?); "
                 "try again when it has ended", path);
        return -1;
    }
    if (H5Fis_hdf5(path) <= 0) {
        hs_error(msg, msglen, HS_EINVAL, "%s: not an HDF5 file (or its first bytes are damaged)", path);
        return -1;
    }
    errno = 0;
    const hid_t f = H5Fopen(path, write ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        const int e = errno;
        if (e == ENOSPC || e == EACCES || e == EROFS || e == EIO)
            hs_error(msg, msglen, HS_EINVAL, "%s: cannot open: %s", path, strerror(e));
        else
            hs_error(msg, msglen, HS_EINVAL, "%s: HDF5 cannot read its superblock or root group (damaged, or "
                     "cut short)", path);
    }
    return f;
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
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    if (a < 0) return -1;
    hid_t sp = H5Aget_space(a), ft = H5Aget_type(a), t = hsi_h5_str_type();
    char *v = NULL;
    /* one variable-length string, or nothing: reading an array into one pointer would overrun */
    int s = sp < 0 || ft < 0 || H5Sget_simple_extent_npoints(sp) != 1 || H5Tget_class(ft) != H5T_STRING ||
            H5Tis_variable_str(ft) <= 0 || H5Aread(a, t, &v) < 0;
    if (!s && v) snprintf(out, len, "%s", v);
    if (v) H5free_memory(v);
    H5Tclose(t);
    if (ft >= 0) H5Tclose(ft);
    if (sp >= 0) H5Sclose(sp);
    H5Aclose(a);
    return s ? -1 : 0;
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

/* Compact for a scalar (its value inside the checksummed object header), chunked with
 * Fletcher32 for more than one value; a dataset of no values is compact too. */
static hid_t dcpl_for(int rank, const hsize_t *dims)
{
    hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
    hsize_t n = 1, chunk[H5S_MAX_RANK];
    for (int i = 0; i < rank; i++) n *= dims[i];
    if (rank == 0 || n == 0) {
        H5Pset_layout(pl, H5D_COMPACT);
        return pl;
    }
    /* one chunk of up to 64 Ki values along the first dimension */
    hsize_t rest = 1;
    for (int i = 1; i < rank; i++) rest *= dims[i], chunk[i] = dims[i];
    const hsize_t rows = (hsize_t)65536 / (rest ? rest : 1);
    chunk[0] = dims[0] < rows ? dims[0] : (rows ? rows : 1);
    H5Pset_chunk(pl, rank, chunk);
    H5Pset_fletcher32(pl);
    return pl;
}

int hsi_h5_ds_write(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims,
                    const void *data, const char *units)
{
    hid_t sp = rank ? H5Screate_simple(rank, dims, NULL) : H5Screate(H5S_SCALAR);
    hid_t pl = dcpl_for(rank, dims);
    hid_t d = H5Dcreate2(loc, name, type, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
    int s = d < 0 ? -1 : 0;
    if (!s && data && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) s = -1;
    if (!s && hsi_h5_attr_str(d, "units", units)) s = -1;
    if (d >= 0) H5Dclose(d);
    H5Pclose(pl);
    H5Sclose(sp);
    return s;
}

hid_t hsi_h5_dcpl_series(int rank, const hsize_t *chunk)
{
    hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(pl, rank, chunk);
    H5Pset_shuffle(pl);
    H5Pset_deflate(pl, 1);
    /* last, so that it checks the bytes on disk: damage is found before inflate sees it */
    H5Pset_fletcher32(pl);
    return pl;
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

static void names_digest(const char *const *names, size_t n, char out[HSI_DIGEST_LEN])
{
    hsi_digest d = hsi_digest_begin();
    for (size_t i = 0; i < n; i++) hsi_digest_str(&d, names[i]);
    hsi_digest_hex(&d, out);
}

int hsi_h5_write_names(hid_t loc, const char *name, const char *const *names, size_t n)
{
    hid_t t = hsi_h5_str_type();
    const hsize_t dims[1] = {n};
    hid_t sp = H5Screate_simple(1, dims, NULL);
    hid_t d = H5Dcreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    char dg[HSI_DIGEST_LEN];
    names_digest(names, n, dg);
    int s = d < 0 || (n > 0 && H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, names) < 0) ||
            hsi_h5_attr_str(d, "units", "1") || hsi_h5_attr_str(d, "digest", dg);
    if (d >= 0) H5Dclose(d);
    H5Sclose(sp);
    H5Tclose(t);
    return s ? -1 : 0;
}

/* The size of the file holding loc (0 if unknown): the bound of any plausible count in it. */
static hsize_t file_size(hid_t loc)
{
    hsize_t size = 0;
    const hid_t f = H5Iget_file_id(loc);
    if (f >= 0) {
        if (H5Fget_filesize(f, &size) < 0) size = 0;
        H5Fclose(f);
    }
    return size;
}

char **hsi_h5_read_names(hid_t loc, const char *name, size_t *n)
{
    *n = 0;
    if (H5Lexists(loc, name, H5P_DEFAULT) <= 0) return NULL;
    hid_t d = H5Dopen2(loc, name, H5P_DEFAULT);
    if (d < 0) return NULL;
    hid_t sp = H5Dget_space(d), ft = H5Dget_type(d), t = hsi_h5_str_type();
    const hssize_t m = sp < 0 ? -1 : H5Sget_simple_extent_npoints(sp);
    /* a 1-D variable-length string dataset whose count the file can hold (each name takes at
     * least a 16-byte heap reference), or nothing */
    const int ok = m >= 0 && sp >= 0 && H5Sget_simple_extent_ndims(sp) == 1 && ft >= 0 &&
                   H5Tget_class(ft) == H5T_STRING && H5Tis_variable_str(ft) > 0 &&
                   (hsize_t)m * 16 <= file_size(loc);
    char **raw = ok ? calloc((size_t)m + 1, sizeof *raw) : NULL;
    char **v = ok ? calloc((size_t)m + 1, sizeof *v) : NULL;
    int s = raw == NULL || v == NULL || (m > 0 && H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw) < 0);
    for (hssize_t i = 0; !s && i < m; i++) s = raw[i] == NULL || (v[i] = strdup(raw[i])) == NULL;
    for (hssize_t i = 0; raw && i < m; i++)
        if (raw[i]) H5free_memory(raw[i]);
    free(raw);
    if (!s && H5Aexists(d, "digest") > 0) {
        /* files since the digest was added carry one: the names must match it */
        char want[64], have[HSI_DIGEST_LEN];
        names_digest((const char *const *)v, (size_t)m, have);
        s = hsi_h5_read_attr_str(d, "digest", want, sizeof want) || strcmp(want, have) != 0;
    }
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

/* ---- verification ---- */

typedef struct verify_ctx {
    hsize_t limit; /* the most bytes a dataset of this file can plausibly hold */
    const char *object;
    char *what;
    size_t wlen;
} verify_ctx;

/* Reads n elements of memory type mt from attribute a or from the selection fs of dataset d
 * into a buffer of the memory space `space` (whose variable-length parts are then freed). */
static int read_values(hid_t a, hid_t d, hid_t mt, hid_t ms, hid_t fs, hid_t space, size_t n)
{
    const size_t size = H5Tget_size(mt);
    if (size == 0) return -1;
    void *buf = calloc(n ? n : 1, size);
    if (buf == NULL) return -1;
    const herr_t r = a >= 0 ? H5Aread(a, mt, buf) : H5Dread(d, mt, ms, fs, H5P_DEFAULT, buf);
    /* strings and other variable-length values were allocated by HDF5 */
    if (r >= 0 && (H5Tdetect_class(mt, H5T_VLEN) > 0 || H5Tdetect_class(mt, H5T_STRING) > 0))
        H5Dvlen_reclaim(mt, space, H5P_DEFAULT, buf);
    free(buf);
    return r < 0 ? -1 : 0;
}

static herr_t verify_attr(hid_t loc, const char *name, const H5A_info_t *info, void *data)
{
    (void)info;
    verify_ctx *c = data;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    hid_t sp = a < 0 ? -1 : H5Aget_space(a), ft = a < 0 ? -1 : H5Aget_type(a);
    hid_t mt = ft < 0 ? -1 : H5Tget_native_type(ft, H5T_DIR_ASCEND);
    const hssize_t n = sp < 0 ? -1 : H5Sget_simple_extent_npoints(sp);
    const size_t size = mt < 0 ? 0 : H5Tget_size(mt);
    /* attributes are small: anything beyond 16 MiB is a damaged dataspace */
    int s = n < 0 || size == 0 || (hsize_t)n * size > ((hsize_t)16 << 20) ||
            read_values(a, -1, mt, sp, sp, sp, (size_t)n);
    if (mt >= 0) H5Tclose(mt);
    if (ft >= 0) H5Tclose(ft);
    if (sp >= 0) H5Sclose(sp);
    if (a >= 0) H5Aclose(a);
    if (s) snprintf(c->what, c->wlen, "%s (attribute %s)", c->object, name);
    return s ? -1 : 0;
}

/* All of dataset d, in pieces of up to PIECE bytes along its first dimension. */
static int verify_data(hid_t d, const verify_ctx *c)
{
    hid_t fs = H5Dget_space(d), ft = H5Dget_type(d);
    hid_t mt = ft < 0 ? -1 : H5Tget_native_type(ft, H5T_DIR_ASCEND);
    const int rank = fs < 0 ? -1 : H5Sget_simple_extent_ndims(fs);
    hsize_t dims[H5S_MAX_RANK];
    const size_t size = mt < 0 ? 0 : H5Tget_size(mt);
    int s = rank < 0 || size == 0 || H5Sget_simple_extent_dims(fs, dims, NULL) < 0;
    hsize_t total = 1, row = 1;
    for (int i = 0; !s && i < rank; i++) {
        /* beyond what the file can hold, even compressed: a damaged dataspace, not a read */
        if (dims[i] && total > c->limit / dims[i]) s = 1;
        else total *= dims[i];
        if (i > 0) row *= dims[i];
    }
    if (!s && total * size > c->limit) s = 1;
    if (!s && (rank == 0 || total == 0)) {
        if (total > 0) s = read_values(-1, d, mt, H5S_ALL, H5S_ALL, fs, 1);
    } else if (!s) {
        const size_t row_bytes = (size_t)row * size;
        hsize_t step = row_bytes >= PIECE ? 1 : (hsize_t)(PIECE / row_bytes);
        for (hsize_t first = 0; !s && first < dims[0]; first += step) {
            hsize_t off[H5S_MAX_RANK] = {0}, count[H5S_MAX_RANK];
            for (int i = 0; i < rank; i++) count[i] = dims[i];
            off[0] = first;
            count[0] = dims[0] - first < step ? dims[0] - first : step;
            hid_t ms = H5Screate_simple(rank, count, NULL);
            s = ms < 0 || H5Sselect_hyperslab(fs, H5S_SELECT_SET, off, NULL, count, NULL) < 0 ||
                read_values(-1, d, mt, ms, fs, ms, (size_t)(count[0] * row));
            if (ms >= 0) H5Sclose(ms);
        }
    }
    if (mt >= 0) H5Tclose(mt);
    if (ft >= 0) H5Tclose(ft);
    if (fs >= 0) H5Sclose(fs);
    return s ? -1 : 0;
}

static herr_t verify_object(hid_t g, const char *name, const H5O_info_t *info, void *data)
{
    verify_ctx *c = data;
    c->object = name;
    hid_t o = H5Oopen(g, name, H5P_DEFAULT);
    hsize_t idx = 0;
    int s = o < 0;
    if (!s && H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_NATIVE, &idx, verify_attr, c) < 0) {
        if (c->what[0] == '\0') snprintf(c->what, c->wlen, "%s (its attributes)", name);
        s = 1;
    }
    if (!s && info->type == H5O_TYPE_DATASET && verify_data(o, c)) {
        snprintf(c->what, c->wlen, "%s", name);
        s = 1;
    }
    if (o >= 0) H5Oclose(o);
    if (s && c->what[0] == '\0') snprintf(c->what, c->wlen, "%s", name);
    return s ? -1 : 0;
}

int hsi_h5_verify(hid_t loc, char *what, size_t wlen)
{
    what[0] = '\0';
    const hsize_t size = file_size(loc);
    verify_ctx c = {.limit = size ? 1024 * size + ((hsize_t)1 << 20) : ((hsize_t)1 << 30), .object = ".",
                    .what = what, .wlen = wlen};
    if (H5Ovisit(loc, H5_INDEX_NAME, H5_ITER_NATIVE, verify_object, &c) < 0) {
        if (what[0] == '\0') snprintf(what, wlen, "%s (its list of members)", c.object);
        return -1;
    }
    return 0;
}

int hsi_h5_fail(char *msg, size_t msglen, const char *what, const char *path)
{
    const int e = errno;
    if (e == EWOULDBLOCK)
        return hs_error(msg, msglen, HS_EINVAL, "%s: %s: open for writing by another process", path, what);
    if (e == ENOSPC || e == EFBIG || e == EDQUOT || e == EACCES || e == EROFS || e == ENOENT || e == EIO ||
        e == EISDIR || e == ENOTDIR || e == ENAMETOOLONG)
        return hs_error(msg, msglen, HS_EINVAL, "%s: %s: %s", path, what, strerror(e));
    return hs_error(msg, msglen, HS_EINVAL, "%s: %s (HDF5 error)", path, what);
}
