#include "h5util.h"

#include <hdf5_hl.h>

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hydroshell/error.h"
#include "study/digest.h"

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

/* The descriptor of f on HDF5's default driver (sec2), with its allocated end; -1 if another
 * driver holds it. */
static int sec2_fd(hid_t f, haddr_t *eoa)
{
    hid_t fapl = H5Fget_access_plist(f);
    const int sec2 = fapl >= 0 && H5Pget_driver(fapl) == H5FD_SEC2;
    if (fapl >= 0) H5Pclose(fapl);
    int *fd = NULL;
    if (!sec2 || H5Fget_eoa(f, eoa) < 0 || H5Fget_vfd_handle(f, H5P_DEFAULT, (void **)&fd) < 0 || fd == NULL) return -1;
    return *fd;
}

int hsi_h5_reserve(hid_t f, unsigned long long bytes)
{
    haddr_t eoa;
    const int fd = sec2_fd(f, &eoa);
    if (fd < 0) return 0;
    struct stat sb;
    if (fstat(fd, &sb) != 0) return -1;
    /* from the end of what is on disk (space HDF5 has allocated but not yet written is not) */
    const unsigned long long from = (unsigned long long)sb.st_size < eoa ? (unsigned long long)sb.st_size : eoa;
    /* allocated, not merely a size: a sparse extension would still fail on a full disk */
    int e;
    do e = posix_fallocate(fd, (off_t)from, (off_t)(eoa - from + bytes));
    while (e == EINTR); /* SIGINT and SIGTERM are caught without SA_RESTART */
    /* only a lack of space stops the change: a filesystem that cannot allocate ahead (EINVAL,
     * EOPNOTSUPP) is written as before */
    if (e != ENOSPC && e != EFBIG && e != EDQUOT && e != EIO) return 0;
    errno = e;
    return -1;
}

void hsi_h5_release(hid_t f)
{
    haddr_t eoa;
    const int fd = sec2_fd(f, &eoa);
    struct stat sb;
    if (fd < 0 || fstat(fd, &sb) != 0 || (unsigned long long)sb.st_size <= (unsigned long long)eoa) return;
    /* past the allocated end lie only the reservation's zeros; a cut that fails leaves them,
     * and HDF5 reads the file as any file longer than it needs */
    const int cut = ftruncate(fd, (off_t)eoa);
    (void)cut;
}

static uint32_t le32(const unsigned char *b)
{
    return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}

static unsigned long long le64(const unsigned char *b)
{
    unsigned long long v = 0;
    for (int i = 7; i >= 0; i--) v = v << 8 | b[i];
    return v;
}

/* The offset, within the collection image c of n bytes, of an object HDF5 1.10 mishandles, or
 * 0 if none: a free-space object (index 0) of size 0, on which its reader loops forever, or an
 * object whose data runs past the collection's end, which its H5HG_read copies from beyond
 * the buffer (a crash). The walk is HDF5's own (H5HG deserialize): a 16-byte header, then
 * objects of a 16-byte header (index, references, reserved, size) and their data, padded to
 * 8 bytes, index 0 being the free space whose size includes its header. *fit receives the size
 * that would make the object harmless. */
static size_t collection_trap(const unsigned char *c, size_t n, unsigned long long *fit)
{
    for (size_t p = 16; p + 16 <= n;) {
        const unsigned idx = (unsigned)c[p] | (unsigned)c[p + 1] << 8;
        const unsigned long long size = le64(c + p + 8);
        if (idx == 0 && size == 0) {
            *fit = n - p; /* the free space to the end */
            return p;
        }
        if (idx && size > n - p - 16) {
            *fit = n - p - 16; /* its data up to the end */
            return p;
        }
        const unsigned long long need = idx ? 16 + ((size + 7) / 8) * 8 : size;
        if (need >= n - p) break;
        p += (size_t)need;
    }
    return 0;
}

/* 1 if the collection image c of n bytes holds object idx with at least len bytes of data
 * (the walk of collection_trap). */
static int collection_has(const unsigned char *c, size_t n, unsigned idx, unsigned long long len)
{
    for (size_t p = 16; p + 16 <= n;) {
        const unsigned oi = (unsigned)c[p] | (unsigned)c[p + 1] << 8;
        const unsigned long long size = le64(c + p + 8);
        if (oi == 0) return 0; /* the free space: no object after it */
        if (oi == idx) return size >= len && size <= n - p - 16;
        const unsigned long long need = 16 + ((size + 7) / 8) * 8;
        if (need >= n - p) return 0;
        p += (size_t)need;
    }
    return 0;
}

/* 1 if each of the m heap references at refs (16 bytes each: length, collection address, index)
 * names an object its collection holds, read from the file's descriptor fd (eoa: its allocated
 * end), each collection once while the references stay in it. HDF5 1.10 takes a reference's
 * index on trust: one past the collection's objects, or of a slot no object fills, makes
 * H5HG_read copy from a wild pointer (a crash, found by the results-file fuzzer). */
static int refs_sound(int fd, haddr_t eoa, const unsigned char *refs, hsize_t m)
{
    unsigned char *c = NULL;
    int ok = 1;
    unsigned long long have = 0; /* the collection in c */
    size_t n = 0;
    for (hsize_t i = 0; ok && i < m; i++) {
        const unsigned char *r = refs + 16 * i;
        const unsigned long long len = le32(r), addr = le64(r + 4);
        const unsigned idx = (unsigned)le32(r + 12);
        if (len == 0) continue; /* an empty string: HDF5 reads no heap */
        if (addr != have || c == NULL) {
            unsigned char h[16];
            free(c);
            c = NULL;
            n = 0;
            ok = addr + 16 <= eoa && pread(fd, h, 16, (off_t)addr) == 16 && memcmp(h, "GCOL", 4) == 0 && h[4] == 1;
            const unsigned long long size = ok ? le64(h + 8) : 0;
            ok = ok && size >= 32 && size <= eoa - addr && size <= ((unsigned long long)64 << 20);
            if (ok) ok = (c = malloc((size_t)size)) != NULL && pread(fd, c, (size_t)size, (off_t)addr) == (ssize_t)size;
            n = ok ? (size_t)size : 0;
            have = addr;
        }
        ok = ok && idx > 0 && idx <= 0xffffu && collection_has(c, n, idx, len);
    }
    free(c);
    return ok;
}

/* 1 if every heap reference of the variable-length string dataset d (m elements) is sound
 * (refs_sound). A contiguous or chunked dataset's data carries no checksum (HDF5 allows no
 * filter on variable-length types), so a damaged index is possible there; a compact one's lies
 * in its checksummed header. The references are read from the file itself, a chunk at a time. */
static int references_sound(hid_t d, hid_t file, hsize_t m)
{
    hid_t pl = H5Dget_create_plist(d);
    const H5D_layout_t layout = pl < 0 ? H5D_LAYOUT_ERROR : H5Pget_layout(pl);
    if (pl >= 0) H5Pclose(pl);
    if (layout == H5D_COMPACT || m == 0) return 1;
    haddr_t eoa, at = layout == H5D_CONTIGUOUS ? H5Dget_offset(d) : 0;
    const int fd = sec2_fd(file, &eoa);
    if (fd < 0 || (layout != H5D_CONTIGUOUS && layout != H5D_CHUNKED)) return 0;
    if (layout == H5D_CONTIGUOUS) {
        if (at == HADDR_UNDEF || at + 16 * m > eoa) return 0;
        unsigned char *refs = malloc((size_t)m * 16);
        const int ok = refs != NULL && pread(fd, refs, (size_t)m * 16, (off_t)at) == (ssize_t)(m * 16) &&
                       refs_sound(fd, eoa, refs, m);
        free(refs);
        return ok;
    }
    hsize_t chunks = 0;
    hid_t sp = H5Dget_space(d);
    int ok = sp >= 0 && H5Dget_num_chunks(d, sp, &chunks) >= 0;
    for (hsize_t k = 0; ok && k < chunks; k++) {
        hsize_t off[H5S_MAX_RANK];
        unsigned mask = 0;
        haddr_t addr = HADDR_UNDEF;
        hsize_t size = 0;
        ok = H5Dget_chunk_info(d, sp, k, off, &mask, &addr, &size) >= 0 && addr != HADDR_UNDEF && size % 16 == 0 &&
             size <= ((hsize_t)64 << 20) && addr + size <= eoa;
        unsigned char *refs = ok ? malloc((size_t)size + 1) : NULL;
        ok = ok && refs != NULL && pread(fd, refs, (size_t)size, (off_t)addr) == (ssize_t)size &&
             refs_sound(fd, eoa, refs, size / 16);
        free(refs);
    }
    if (sp >= 0) H5Sclose(sp);
    return ok;
}

int hsi_h5_strings_sound(hid_t d)
{
    hid_t sp = H5Dget_space(d), t = H5Dget_type(d), file = H5Iget_file_id(d);
    const hssize_t m = sp < 0 ? -1 : H5Sget_simple_extent_npoints(sp);
    const int vstr = t >= 0 && H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) > 0;
    const int ok = !vstr || (m >= 0 && file >= 0 && references_sound(d, file, (hsize_t)m));
    if (file >= 0) H5Fclose(file);
    if (t >= 0) H5Tclose(t);
    if (sp >= 0) H5Sclose(sp);
    return ok;
}

int hsi_h5_superblock_version(const char *path)
{
    unsigned char b[9];
    FILE *f = fopen(path, "rb");
    if (f == NULL) return -1;
    const size_t n = fread(b, 1, sizeof b, f);
    fclose(f);
    static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    return n == sizeof b && memcmp(b, sig, 8) == 0 ? b[8] : -1;
}

unsigned long long hsi_h5_recorded_eof(const char *path)
{
    unsigned char b[64];
    FILE *f = fopen(path, "rb");
    if (f == NULL) return 0;
    const size_t n = fread(b, 1, sizeof b, f);
    fclose(f);
    static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    if (n < 48 || memcmp(b, sig, 8) != 0) return 0;
    size_t at;
    if (b[8] == 0 && b[13] == 8)
        at = 40; /* v0: base, free space, EOF */
    else if (b[8] == 1 && b[13] == 8)
        at = 44; /* v1: 4 bytes more before them */
    else if ((b[8] == 2 || b[8] == 3) && b[9] == 8)
        at = 28; /* v2/3: base, extension, EOF */
    else
        return 0;
    return le64(b + at);
}

/* Jenkins' lookup3 (hashlittle), byte by byte as HDF5 computes the checksum of its 1.8 format
 * metadata (H5_checksum_lookup3): the words little-endian whatever the machine. */
#define ROT(x, k) (((x) << (k)) ^ ((x) >> (32 - (k))))
static uint32_t lookup3(const unsigned char *k, size_t length)
{
    uint32_t a, b, c;
    a = b = c = 0xdeadbeefu + (uint32_t)length;
    for (; length > 12; length -= 12, k += 12) {
        a += (uint32_t)k[0] | (uint32_t)k[1] << 8 | (uint32_t)k[2] << 16 | (uint32_t)k[3] << 24;
        b += (uint32_t)k[4] | (uint32_t)k[5] << 8 | (uint32_t)k[6] << 16 | (uint32_t)k[7] << 24;
        c += (uint32_t)k[8] | (uint32_t)k[9] << 8 | (uint32_t)k[10] << 16 | (uint32_t)k[11] << 24;
        a -= c, a ^= ROT(c, 4), c += b;
        b -= a, b ^= ROT(a, 6), a += c;
        c -= b, c ^= ROT(b, 8), b += a;
        a -= c, a ^= ROT(c, 16), c += b;
        b -= a, b ^= ROT(a, 19), a += c;
        c -= b, c ^= ROT(b, 4), b += a;
    }
    if (length == 0) return c;
    uint32_t w[3] = {a, b, c};
    for (size_t i = 0; i < length; i++) w[i / 4] += (uint32_t)k[i] << (8 * (i % 4));
    a = w[0], b = w[1], c = w[2];
    c ^= b, c -= ROT(b, 14);
    a ^= c, a -= ROT(c, 11);
    b ^= a, b -= ROT(a, 25);
    c ^= b, c -= ROT(b, 16);
    a ^= c, a -= ROT(c, 4);
    b ^= a, b -= ROT(a, 14);
    c ^= b, c -= ROT(b, 24);
    return c;
}
#undef ROT

static const unsigned char h5_signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};

/* 1 if b is a superblock of version 2 or 3 as HDF5 1.10 reads one of a file of `size` bytes
 * written without a user block: 8-byte addresses and lengths, base address 0, its root group
 * header (and extension, if any) past it and within the file, its checksum right. The EOF it
 * records may exceed size (a file cut short). */
static int superblock_sound(const unsigned char *b, unsigned long long size)
{
    const unsigned long long base = le64(b + 12), ext = le64(b + 20), eof = le64(b + 28), root = le64(b + 36);
    return memcmp(b, h5_signature, 8) == 0 && (b[8] == 2 || b[8] == 3) && b[9] == 8 && b[10] == 8 &&
           (b[11] & ~7u) == 0 && base == 0 && root >= HSI_H5_SUPERBLOCK && root < size && root < eof &&
           (ext == ~0ull || (ext >= HSI_H5_SUPERBLOCK && ext < size && ext < eof)) && lookup3(b, 44) == le32(b + 44);
}

int hsi_h5_superblock_repair(const char *path, unsigned char sb[HSI_H5_SUPERBLOCK], unsigned long long *eof)
{
    *eof = 0;
    FILE *f = fopen(path, "rb");
    if (f == NULL) return 0;
    struct stat st;
    unsigned char b[HSI_H5_SUPERBLOCK + 4];
    const int got = fstat(fileno(f), &st) == 0 && fread(b, 1, sizeof b, f) == sizeof b;
    long long root_at = -1; /* where the stored root address points, if inside the file */
    unsigned char at_root[4] = {0}, at_end[4] = {0};
    const unsigned long long size = got ? (unsigned long long)st.st_size : 0;
    if (got && le64(b + 36) < size - 4 && fseek(f, (long)le64(b + 36), SEEK_SET) == 0 && fread(at_root, 1, 4, f) == 4)
        root_at = (long long)le64(b + 36);
    memcpy(at_end, b + HSI_H5_SUPERBLOCK, 4);
    fclose(f);
    /* a superblock whose checksum is right is what was written: the damage is elsewhere */
    if (!got || (memcmp(b, h5_signature, 8) == 0 && (b[8] == 2 || b[8] == 3) && lookup3(b, 44) == le32(b + 44)))
        return 0;
    /* one bit wrong: the checksum tells which (a false match has odds of 384 in 2^32) */
    for (int bit = 0; bit < 8 * HSI_H5_SUPERBLOCK; bit++) {
        memcpy(sb, b, HSI_H5_SUPERBLOCK);
        sb[bit / 8] ^= (unsigned char)(1u << (bit % 8));
        if (superblock_sound(sb, size)) {
            *eof = le64(sb + 28);
            return 1;
        }
    }
    /* more damage: rebuilt from what hydroshell's files hold, but never for the format before
     * 1.8, which carries no checksum by which HDF5 could refuse a wrong guess */
    if (memcmp(b, h5_signature, 8) == 0 && (b[8] == 0 || b[8] == 1)) return 0;
    unsigned long long root;
    if (root_at >= HSI_H5_SUPERBLOCK && memcmp(at_root, "OHDR", 4) == 0)
        root = (unsigned long long)root_at;
    else if (memcmp(at_end, "OHDR", 4) == 0)
        root = HSI_H5_SUPERBLOCK; /* where HDF5 puts the root group of a file without extension */
    else
        return 0;
    memset(sb, 0, HSI_H5_SUPERBLOCK);
    memcpy(sb, h5_signature, 8);
    sb[8] = 2, sb[9] = 8, sb[10] = 8;
    for (int i = 0; i < 8; i++) {
        sb[20 + i] = 0xff; /* no extension */
        sb[28 + i] = (unsigned char)(size >> (8 * i));
        sb[36 + i] = (unsigned char)(root >> (8 * i));
    }
    const uint32_t sum = lookup3(sb, 44);
    for (int i = 0; i < 4; i++) sb[44 + i] = (unsigned char)(sum >> (8 * i));
    *eof = size;
    return 2;
}

long long hsi_h5_heap_trap(const char *path, int fix)
{
    FILE *f = fopen(path, fix ? "r+b" : "rb");
    if (f == NULL) return -1;
    struct stat sb;
    if (fstat(fileno(f), &sb) != 0) {
        fclose(f);
        return -1;
    }
    const size_t block = (size_t)1 << 20, keep = 3;
    unsigned char *buf = malloc(block + keep);
    long long found = -1;
    size_t have = 0;    /* bytes in buf */
    long long base = 0; /* file offset of buf[0] */
    for (int more = buf != NULL; more;) {
        const size_t n = fread(buf + have, 1, block, f);
        more = n == block;
        have += n;
        for (size_t i = 0; i + 4 <= have; i++) {
            /* to the next 'G' at memchr's speed: the scan reads every byte of the file */
            const unsigned char *g = memchr(buf + i, 'G', have - 3 - i);
            if (g == NULL) break;
            i = (size_t)(g - buf);
            if (memcmp(buf + i, "GCOL", 4) != 0) continue;
            /* a candidate: version 1, and a size the file can hold (else HDF5 fails, no loop) */
            unsigned char h[16];
            const long long at = base + (long long)i;
            const long pos = ftell(f);
            unsigned long long size = 0;
            if (fseek(f, (long)at, SEEK_SET) == 0 && fread(h, 1, 16, f) == 16 && h[4] == 1) size = le64(h + 8);
            if (size >= 32 && size <= ((unsigned long long)64 << 20) && (long long)size <= (long long)sb.st_size - at) {
                unsigned char *c = malloc((size_t)size);
                if (c && fseek(f, (long)at, SEEK_SET) == 0 && fread(c, 1, (size_t)size, f) == (size_t)size) {
                    unsigned long long fit;
                    for (size_t trap; (trap = collection_trap(c, (size_t)size, &fit)) != 0;) {
                        if (found < 0) found = at;
                        if (!fix) break;
                        /* the object made harmless, written back */
                        for (int k = 0; k < 8; k++) c[trap + 8 + (size_t)k] = (unsigned char)(fit >> (8 * k));
                        if (fseek(f, (long)at, SEEK_SET) != 0 || fwrite(c, 1, (size_t)size, f) != (size_t)size) break;
                    }
                }
                free(c);
            }
            fseek(f, pos, SEEK_SET);
            if (found >= 0 && !fix) break;
        }
        if (found >= 0 && !fix) break;
        /* the last bytes again with the next block: a signature across the boundary */
        const size_t tail = have < keep ? have : keep;
        memmove(buf, buf + have - tail, tail);
        base += (long long)(have - tail);
        have = tail;
    }
    free(buf);
    fclose(f);
    return found;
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
        hs_error(msg, msglen, HS_EINVAL,
                 "%s: open for writing by another process (a batch still running?); "
                 "try again when it has ended",
                 path);
        return -1;
    }
    if (H5Fis_hdf5(path) <= 0) {
        hs_error(msg, msglen, HS_EINVAL, "%s: not an HDF5 file (or its first bytes are damaged)", path);
        return -1;
    }
    const long long trap = hsi_h5_heap_trap(path, 0);
    if (trap >= 0) {
        hs_error(msg, msglen, HS_EINVAL,
                 "%s: its global heap (the store of its strings) is damaged at byte %lld, which "
                 "HDF5 cannot read safely (hydroshell salvage reads around it)",
                 path, trap);
        return -1;
    }
    errno = 0;
    const hid_t f = H5Fopen(path, write ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        const int e = errno;
        if (e == ENOSPC || e == EACCES || e == EROFS || e == EIO)
            hs_error(msg, msglen, HS_EINVAL, "%s: cannot open: %s", path, strerror(e));
        else if (hsi_h5_recorded_eof(path) > (unsigned long long)sb.st_size)
            hs_error(msg, msglen, HS_EINVAL,
                     "%s: the file is cut short (%lld of its %llu bytes), which HDF5 will not "
                     "open",
                     path, (long long)sb.st_size, hsi_h5_recorded_eof(path));
        else
            hs_error(msg, msglen, HS_EINVAL, "%s: HDF5 cannot read its superblock or root group (damaged)", path);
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

static int attr_scalar(hid_t loc, const char *name, hid_t file_type, hid_t mem_type, const void *v)
{
    if (H5Aexists(loc, name) > 0 && H5Adelete(loc, name) < 0) return -1;
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, file_type, sp, H5P_DEFAULT, H5P_DEFAULT);
    int s = a < 0 ? -1 : H5Awrite(a, mem_type, v) < 0 ? -1 : 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    return s;
}

int hsi_h5_attr_double(hid_t loc, const char *name, double v)
{
    return attr_scalar(loc, name, H5T_NATIVE_DOUBLE, H5T_NATIVE_DOUBLE, &v);
}

int hsi_h5_attr_int(hid_t loc, const char *name, int v)
{
    return attr_scalar(loc, name, H5T_STD_I32LE, H5T_NATIVE_INT, &v);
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
            (H5Tget_class(t) != H5T_FLOAT && H5Tget_class(t) != H5T_INTEGER) || H5Aread(a, H5T_NATIVE_DOUBLE, v) < 0;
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

int hsi_h5_ds_write(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims, const void *data,
                    const char *units)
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

hid_t hsi_h5_dcpl_series(int rank, const hsize_t *chunk, int deflate)
{
    hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(pl, rank, chunk);
    if (deflate > 0) {
        H5Pset_shuffle(pl);
        H5Pset_deflate(pl, (unsigned)deflate);
    }
    /* last, so that it checks the bytes on disk: damage is found before inflate sees it */
    H5Pset_fletcher32(pl);
    return pl;
}

int hsi_h5_make_scale(hid_t g, const char *name)
{
    if (H5Lexists(g, name, H5P_DEFAULT) <= 0) return 0;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    int s = d < 0 || H5DSset_scale(d, name) < 0;
    if (d >= 0) H5Dclose(d);
    return s ? -1 : 0;
}

int hsi_h5_index(hid_t g, const char *name, size_t n)
{
    long *v = malloc((n + 1) * sizeof *v);
    if (v == NULL) return -1;
    for (size_t i = 0; i < n; i++) v[i] = (long)i;
    const hsize_t dims[1] = {n};
    int s = hsi_h5_ds_write(g, name, H5T_NATIVE_LONG, 1, dims, n ? v : NULL, "1");
    free(v);
    return s;
}

int hsi_h5_index_scale(hid_t g, const char *name, size_t n)
{
    return hsi_h5_index(g, name, n) || hsi_h5_make_scale(g, name);
}

int hsi_h5_attach(hid_t g, const char *ds, const char *scale, unsigned dim)
{
    if (H5Lexists(g, ds, H5P_DEFAULT) <= 0 || H5Lexists(g, scale, H5P_DEFAULT) <= 0) return 0;
    hid_t d = H5Dopen2(g, ds, H5P_DEFAULT), sc = H5Dopen2(g, scale, H5P_DEFAULT);
    int s = d < 0 || sc < 0 || H5DSattach_scale(d, sc, dim) < 0;
    if (d >= 0) H5Dclose(d);
    if (sc >= 0) H5Dclose(sc);
    return s ? -1 : 0;
}

/* The extent of dataset `name` of g along dim, or -1 (absent, of lower rank, not a dataset). */
static long long extent_of(hid_t g, const char *name, unsigned dim)
{
    H5O_info_t info;
    if (H5Oget_info_by_name(g, name, &info, H5P_DEFAULT) < 0 || info.type != H5O_TYPE_DATASET) return -1;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT), sp = d < 0 ? -1 : H5Dget_space(d);
    hsize_t dims[H5S_MAX_RANK];
    const int rank = sp < 0 ? -1 : H5Sget_simple_extent_dims(sp, dims, NULL);
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    return rank > (int)dim ? (long long)dims[dim] : -1;
}

int hsi_h5_attach_all(hid_t g, const char *scale, unsigned dim)
{
    const long long n = extent_of(g, scale, 0);
    if (n < 0) return 0;
    H5G_info_t gi;
    int s = H5Gget_info(g, &gi) < 0;
    for (hsize_t i = 0; !s && i < gi.nlinks; i++) {
        char name[256];
        const ssize_t len = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
        if (len < 0 || (size_t)len >= sizeof name) {
            s = 1;
            break;
        }
        if (strcmp(name, scale) == 0 || extent_of(g, name, dim) != n) continue;
        hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
        /* another scale (a coordinate) keeps its own dimension */
        const htri_t other = d < 0 ? -1 : H5DSis_scale(d);
        if (d >= 0) H5Dclose(d);
        s = other < 0 || (!other && hsi_h5_attach(g, name, scale, dim));
    }
    return s ? -1 : 0;
}

double hsi_h5_scalar(hid_t g, const char *name)
{
    double v = (double)NAN;
    if (g < 0 || H5Lexists(g, name, H5P_DEFAULT) <= 0) return v;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT), sp = d >= 0 ? H5Dget_space(d) : -1;
    if (sp < 0 || H5Sget_simple_extent_npoints(sp) != 1 ||
        H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) < 0)
        v = (double)NAN;
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    return v;
}

double hsi_h5_last(hid_t g, const char *name)
{
    double v = (double)NAN;
    if (g < 0 || H5Lexists(g, name, H5P_DEFAULT) <= 0) return v;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT), sp = d >= 0 ? H5Dget_space(d) : -1;
    hsize_t n = 0;
    if (sp >= 0 && H5Sget_simple_extent_ndims(sp) == 1 && H5Sget_simple_extent_dims(sp, &n, NULL) == 1 && n > 0) {
        const hsize_t off = n - 1, one = 1;
        hid_t ms = H5Screate_simple(1, &one, NULL);
        if (H5Sselect_hyperslab(sp, H5S_SELECT_SET, &off, NULL, &one, NULL) < 0 ||
            H5Dread(d, H5T_NATIVE_DOUBLE, ms, sp, H5P_DEFAULT, &v) < 0)
            v = (double)NAN;
        H5Sclose(ms);
    }
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    return v;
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
                   H5Tget_class(ft) == H5T_STRING && H5Tis_variable_str(ft) > 0 && (hsize_t)m * 16 <= file_size(loc);
    hid_t file = ok ? H5Iget_file_id(loc) : -1;
    const int sound = ok && file >= 0 && references_sound(d, file, (hsize_t)m);
    if (file >= 0) H5Fclose(file);
    char **raw = sound ? calloc((size_t)m + 1, sizeof *raw) : NULL;
    char **v = sound ? calloc((size_t)m + 1, sizeof *v) : NULL;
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
    hsize_t limit;    /* the most bytes a dataset of this file can plausibly hold */
    hsi_digest *dg;   /* NULL, or where the values read go (hsi_h5_digest_data) */
    char object[512]; /* the object being read (H5Ovisit's name lives only in its callback) */
    char *what;
    size_t wlen;
} verify_ctx;

/* 1 for a type whose values in memory hold pointers (variable-length strings or sequences):
 * their bytes are not the data. */
static int has_pointers(hid_t t)
{
    switch (H5Tget_class(t)) {
    case H5T_VLEN: return 1;
    case H5T_STRING: return H5Tis_variable_str(t) != 0;
    case H5T_COMPOUND:
        for (int i = 0, n = H5Tget_nmembers(t); i < n; i++) {
            hid_t m = H5Tget_member_type(t, (unsigned)i);
            const int p = m < 0 || has_pointers(m);
            if (m >= 0) H5Tclose(m);
            if (p) return 1;
        }
        return 0;
    case H5T_ARRAY: {
        hid_t b = H5Tget_super(t);
        const int p = b < 0 || has_pointers(b);
        if (b >= 0) H5Tclose(b);
        return p;
    }
    default: return 0;
    }
}

/* Reads n elements of memory type mt from attribute a or from the selection fs of dataset d
 * into a buffer of the memory space `space` (whose variable-length parts are then freed); with
 * dg, the bytes read go into that digest (types without pointers only). */
static int read_values(hid_t a, hid_t d, hid_t mt, hid_t ms, hid_t fs, hid_t space, size_t n, hsi_digest *dg)
{
    const size_t size = H5Tget_size(mt);
    if (size == 0) return -1;
    void *buf = calloc(n ? n : 1, size);
    if (buf == NULL) return -1;
    const herr_t r = a >= 0 ? H5Aread(a, mt, buf) : H5Dread(d, mt, ms, fs, H5P_DEFAULT, buf);
    if (r >= 0 && dg && !has_pointers(mt)) hsi_digest_bytes(dg, buf, n * size);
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
    /* hydroshell's attributes hold one value, a dimension list a few: a dataspace of more than
     * 4096 values, or beyond 16 MiB, is damaged (HDF5 would convert each of them) */
    int s = n < 0 || n > 4096 || size == 0 || (hsize_t)n * size > ((hsize_t)16 << 20) ||
            read_values(a, -1, mt, sp, sp, sp, (size_t)n, NULL);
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
    if (!s && c->dg) {
        hsi_digest_bytes(c->dg, &rank, sizeof rank);
        hsi_digest_bytes(c->dg, dims, (size_t)rank * sizeof *dims);
    }
    hsize_t total = 1, row = 1;
    for (int i = 0; !s && i < rank; i++) {
        /* beyond what the file can hold, even compressed: a damaged dataspace, not a read */
        if (dims[i] && total > c->limit / dims[i])
            s = 1;
        else
            total *= dims[i];
        if (i > 0) row *= dims[i];
    }
    if (!s && total * size > c->limit) s = 1;
    if (!s && (rank == 0 || total == 0)) {
        if (total > 0) s = read_values(-1, d, mt, H5S_ALL, H5S_ALL, fs, 1, c->dg);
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
                read_values(-1, d, mt, ms, fs, ms, (size_t)(count[0] * row), c->dg);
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
    snprintf(c->object, sizeof c->object, "%s", name);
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

/* The most bytes a dataset of loc's file can plausibly hold, even compressed. */
static hsize_t plausible_bytes(hid_t loc)
{
    const hsize_t size = file_size(loc);
    return size ? 1024 * size + ((hsize_t)1 << 20) : ((hsize_t)1 << 30);
}

int hsi_h5_digest_data(hid_t d, hsi_digest *dg)
{
    verify_ctx c = {.limit = plausible_bytes(d), .dg = dg, .object = "."};
    return verify_data(d, &c);
}

int hsi_h5_verify(hid_t loc, char *what, size_t wlen)
{
    what[0] = '\0';
    verify_ctx c = {.limit = plausible_bytes(loc), .object = ".", .what = what, .wlen = wlen};
    /* c.object: the last object reached, for a listing that fails past it */
    if (H5Ovisit(loc, H5_INDEX_NAME, H5_ITER_NATIVE, verify_object, &c) < 0) {
        if (what[0] == '\0') snprintf(what, wlen, "the list of its members (after %s)", c.object);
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
