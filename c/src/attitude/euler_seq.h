/*
 * euler_seq.h — Euler-angle sequences by name: the parser of quatnav.h
 * (qn_euler_seq_parse, "ZYX" intrinsic, "xyz" extrinsic) and the intrinsic
 * axes equivalent to a sequence, which the formulas of euler.h take. Included
 * once by attitude.c, before the formulas. Not a public header.
 */

int qn_euler_seq_parse(const char *name, qn_euler_seq *seq)
{
    qn_euler_seq s;
    int n, upper = 0, lower = 0;
    if (name == 0)
        return 0;
    for (n = 0; n < 3; n++) {
        char ch = name[n];
        if (ch >= 'x' && ch <= 'z') {
            s.axis[n] = ch - 'x';
            lower++;
        } else if (ch >= 'X' && ch <= 'Z') {
            s.axis[n] = ch - 'X';
            upper++;
        } else {
            return 0; /* also the end of a shorter string */
        }
    }
    if (name[3] != '\0' || (upper != 3 && lower != 3) || s.axis[1] == s.axis[0] ||
        s.axis[2] == s.axis[1])
        return 0;
    s.extrinsic = lower == 3;
    *seq = s;
    return 1;
}

/* The intrinsic axes equivalent to seq in ax[0..2] (an extrinsic a0-a1-a2 is the
 * intrinsic a2-a1-a0 with the angles reversed); 0 for an invalid seq. */
static int qn_seq_intrinsic(qn_euler_seq seq, int ax[3])
{
    const int *a = seq.axis;
    int n;
    for (n = 0; n < 3; n++)
        if (a[n] < 0 || a[n] > 2)
            return 0;
    if (a[1] == a[0] || a[2] == a[1] || (seq.extrinsic != 0 && seq.extrinsic != 1))
        return 0;
    ax[0] = a[seq.extrinsic ? 2 : 0];
    ax[1] = a[1];
    ax[2] = a[seq.extrinsic ? 0 : 2];
    return 1;
}
