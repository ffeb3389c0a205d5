/*
 * The plane equations' 64-bit path (hw/func/setup.c, gs_hw_plane_eq) against the 128-bit path,
 * bit for bit, at the fixed-point formats' extremes: vertices anywhere in the guard band
 * (|X|, |Y| <= 2^14 pixels 2^8 sub-pixels), values 0 .. 2^48 - 1 (32-bit depth codes with 16
 * fraction bits), anchors 0 .. 8191, subpixel bits 0..8, and magnitudes drawn bit-length by
 * bit-length so that many triangles sit exactly on the range analysis' limit
 * b(W) + b(D) + max(b(A), s) = 58 and just past it.  Where the analysis allows 64 bits, the three
 * coefficients must equal the 128-bit ones; where it does not, the 64-bit path must refuse and the
 * automatic path must give the 128-bit result.  The bit lengths are computed here on their own.
 */
#include "testutil.h"

#include "grecosim/hw.h"

#include <stdint.h>
#include <string.h>

static int nbits(int64_t x)
{
    uint64_t u = x < 0 ? (uint64_t)0 - (uint64_t)x : (uint64_t)x;
    int b = 0;
    while (u) {
        b++;
        u >>= 1;
    }
    return b;
}

static int max3(int a, int b, int c) { return a > b ? (a > c ? a : c) : (b > c ? b : c); }

/* A signed value with |v| < 2^e, its top bit usually set (so its bit length is e). */
static int64_t with_bits(uint64_t *rs, int e)
{
    int64_t v;
    if (e <= 0)
        return 0;
    v = (int64_t)(gt_xorshift(rs) & (((uint64_t)1 << e) - 1));
    if (gt_xorshift(rs) & 3)
        v |= (int64_t)1 << (e - 1);
    return (gt_xorshift(rs) & 1) ? -v : v;
}

int main(void)
{
    uint64_t rs = 0x9E3779B97F4A7C15ull;
    const int64_t lim = (int64_t)GS_HW_GUARD_PX << 8, vmax = ((int64_t)1 << 48) - 1;
    long n64 = 0, n128 = 0, at_limit = 0, past_limit = 0, bad64 = 0, badref = 0, badauto = 0, n;
    int worst_sum = 0;
    for (n = 0; n < 400000; n++) {
        int64_t X[3], Y[3], V[3], area2, ic, jc, r64[3], r128[3], rauto[3], ax, ay;
        int s = (int)(gt_xorshift(&rs) % 9), ed = 1 + (int)(gt_xorshift(&rs) % 23), ew = (int)(gt_xorshift(&rs) % 49);
        int k, sum, p64, pa;
        int64_t one = (int64_t)1 << s;
        /* X0, Y0 anywhere in the band; the other vertices within 2^ed of it and in the band */
        X[0] = with_bits(&rs, 1 + (int)(gt_xorshift(&rs) % 23));
        Y[0] = with_bits(&rs, 1 + (int)(gt_xorshift(&rs) % 23));
        if (X[0] > lim || X[0] < -lim) X[0] /= 2;
        if (Y[0] > lim || Y[0] < -lim) Y[0] /= 2;
        for (k = 1; k < 3; k++) {
            X[k] = X[0] + with_bits(&rs, ed);
            Y[k] = Y[0] + with_bits(&rs, ed);
            if (X[k] > lim) X[k] = lim;
            if (X[k] < -lim) X[k] = -lim;
            if (Y[k] > lim) Y[k] = lim;
            if (Y[k] < -lim) Y[k] = -lim;
        }
        area2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
        if (area2 == 0)
            continue;
        if (area2 < 0) { /* CCW, as gs_hw_setup orders them */
            int64_t t = X[1]; X[1] = X[2]; X[2] = t;
            t = Y[1]; Y[1] = Y[2]; Y[2] = t;
            area2 = -area2;
        }
        V[0] = (int64_t)(gt_xorshift(&rs) & (uint64_t)vmax);
        for (k = 1; k < 3; k++) {
            V[k] = V[0] + with_bits(&rs, ew);
            if (V[k] < 0) V[k] = 0;
            if (V[k] > vmax) V[k] = vmax;
        }
        ic = (int64_t)(gt_xorshift(&rs) % 8192);
        jc = (int64_t)(gt_xorshift(&rs) % 8192);
        ax = 2 * one * ic + one - 2 * X[0];
        ay = 2 * one * jc + one - 2 * Y[0];
        sum = max3(nbits(V[1] - V[0]), nbits(V[2] - V[0]), 0) +
              max3(max3(nbits(X[1] - X[0]), nbits(Y[1] - Y[0]), 0), nbits(X[2] - X[0]), nbits(Y[2] - Y[0])) +
              max3(nbits(ax), nbits(ay), s);
        if (sum > worst_sum)
            worst_sum = sum;
        at_limit += sum == 58;
        past_limit += sum == 59;
        p64 = gs_hw_plane_eq(X, Y, V, area2, s, ic, jc, GS_HW_PLANE_64, &r64[0], &r64[1], &r64[2]);
        badref += gs_hw_plane_eq(X, Y, V, area2, s, ic, jc, GS_HW_PLANE_128, &r128[0], &r128[1], &r128[2]) != 128;
        pa = gs_hw_plane_eq(X, Y, V, area2, s, ic, jc, GS_HW_PLANE_AUTO, &rauto[0], &rauto[1], &rauto[2]);
        if ((sum <= 58) != (p64 == 64) || pa != (sum <= 58 ? 64 : 128))
            bad64++;
        if (p64 == 64) {
            n64++;
            if (memcmp(r64, r128, sizeof r64) != 0) {
                if (bad64 < 5)
                    printf("  64 != 128: s %d X %lld %lld %lld Y %lld %lld %lld V %lld %lld %lld\n", s, (long long)X[0],
                           (long long)X[1], (long long)X[2], (long long)Y[0], (long long)Y[1], (long long)Y[2],
                           (long long)V[0], (long long)V[1], (long long)V[2]);
                bad64++;
            }
        } else {
            n128++;
        }
        badauto += memcmp(rauto, r128, sizeof rauto) != 0;
    }
    printf("  %ld triangles: 64-bit path allowed for %ld, refused for %ld; %ld exactly at the limit (58 bits), "
           "%ld one bit past it; largest bit sum %d\n", n64 + n128, n64, n128, at_limit, past_limit, worst_sum);
    gt_check(bad64 == 0, "64-bit path: taken exactly where b(W) + b(D) + max(b(A), s) <= 58 and equal to the "
                         "128-bit path bit for bit there (%ld mismatches)", bad64);
    gt_check(badauto == 0, "automatic path equal to the 128-bit path on every triangle (%ld mismatches)", badauto);
    gt_check(badref == 0, "128-bit path always taken when asked (%ld not)", badref);
    gt_check(at_limit >= 1000 && past_limit >= 1000 && n64 >= 10000 && n128 >= 10000,
             "coverage: %ld at the limit, %ld past it, %ld on 64 bits, %ld on 128 (each at least 1000 / 10000)",
             at_limit, past_limit, n64, n128);
    return gt_finish("test_plane64");
}
