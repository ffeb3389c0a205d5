#!/usr/bin/env python3
"""Writes the small hand-made IGES files of tests/data/iges (run from this folder; the files are
committed, this script only records how they were made).  Each entity is written out by hand below
(type, form, status, colour, parameters); the packing into 80-column records follows IGES 5.3
section 2 like any writer.  The malformed files are edits of the good ones, named bad_*.igs."""


def pack(text, cols):
    out, pos = [], 0
    while pos < len(text):
        end, last = pos, pos
        while end < len(text) and end - pos < cols:
            end += 1
            if text[end - 1] in ',;':
                last = end
        if end < len(text) and last > pos:
            end = last
        out.append(text[pos:end])
        pos = end
    return out


def igs(entities, unit_flag=6, unit_name='M', scale='1.0', start='grecosim test file', sender='4Htest'):
    """entities: list of dicts type, params (without the type), form, status, colour, xform."""
    g = ('1H,,1H;,%s,8Htest.igs,4Htest,4Htest,32,38,6,308,15,4Htest,%s,%d,%dH%s,1,0.001,'
         '15H20261213.200000,1.0E-9,100.0,,,11,0,15H20261213.200000;' % (sender, scale, unit_flag, len(unit_name),
                                                                         unit_name))
    srec = ['%-72sS%7d' % (start, 1)]
    grec = ['%-72sG%7d' % (t, k + 1) for k, t in enumerate(pack(g, 72))]
    drec, prec = [], []
    pd = 1
    for k, e in enumerate(entities):
        de = 2 * k + 1
        lines = pack('%d,%s' % (e['type'], e['params']), 64)
        drec.append('%8d%8d%8d%8d%8d%8d%8d%8d%8s' % (e['type'], pd, 0, 0, 0, 0, e.get('xform', 0), 0,
                                                     e.get('status', '00000000')) + 'D%7d' % (len(drec) + 1))
        drec.append('%8d%8d%8d%8d%8d%8s%8s%8s%8d' % (e['type'], 0, e.get('colour', 0), len(lines), e.get('form', 0),
                                                     '', '', '', 0) + 'D%7d' % (len(drec) + 1))
        for t in lines:
            prec.append('%-64s %7d' % (t, de) + 'P%7d' % (len(prec) + 1))
        pd += len(lines)
    trec = ['S%7dG%7dD%7dP%7d%40sT%7d' % (len(srec), len(grec), len(drec), len(prec), '', 1)]
    return srec + grec + drec + prec + trec


def write(name, recs, sep='\n'):
    with open(name, 'w', newline='') as f:
        f.write(sep.join(recs) + sep)


def plane(x0, y0, x1, y1, z=0.0, status='00000000', colour=0, xform=0):
    # bilinear 128: K1=K2=1, M1=M2=1, polynomial; knots 0 0 1 1; corners u fastest
    pts = [(x0, y0, z), (x1, y0, z), (x0, y1, z), (x1, y1, z)]
    p = '1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,'
    p += ','.join('%s,%s,%s' % tuple(map(str, q)) for q in pts) + ',0.,1.,0.,1.;'
    return dict(type=128, params=p, status=status, colour=colour, xform=xform)


def line(a, b, status='00010500'):
    return dict(type=110, params='%r,%r,%r,%r,%r,%r;' % (a + b), status=status)


# 1. a 10 x 5 inch plane patch (unit flag 1): metres 0.254 x 0.127
write('plane_inch.igs', igs([plane(0.0, 0.0, 10.0, 5.0)], unit_flag=1, unit_name='IN'))
# 5. the same without line breaks, 6. with zero-padded sequence numbers, CRLF line ends
write('nobreak.igs', igs([plane(0.0, 0.0, 10.0, 5.0)], unit_flag=1, unit_name='IN'), sep='')
write('zeropad.igs', [r[:73] + '%07d' % int(r[73:]) for r in igs([plane(0.0, 0.0, 10.0, 5.0)], unit_flag=1,
                                                                   unit_name='IN')], sep='\r\n')

# 2. a 144 with a hole: 100 x 100 mm plate (unit flag 2), outer boundary a 102 of four 110 lines
# in parameter space, a hole: a 100 circle of radius 0.25 at (0.5, 0.5) in parameter space
ents = [plane(0.0, 0.0, 100.0, 100.0, status='00010000'),                       # DE 1
        line((0.0, 0.0, 0.0), (1.0, 0.0, 0.0)), line((1.0, 0.0, 0.0), (1.0, 1.0, 0.0)),  # DE 3, 5
        line((1.0, 1.0, 0.0), (0.0, 1.0, 0.0)), line((0.0, 1.0, 0.0), (0.0, 0.0, 0.0)),  # DE 7, 9
        dict(type=102, params='4,3,5,7,9;', status='00010500'),                    # DE 11
        dict(type=142, params='0,1,11,0,1;', status='00010000'),                   # DE 13
        dict(type=100, params='0.,0.5,0.5,0.75,0.5,0.75,0.5;', status='00010500'),  # DE 15
        dict(type=142, params='0,1,15,0,1;', status='00010000'),                   # DE 17
        dict(type=144, params='1,1,1,13,17;')]                                     # DE 19
write('hole.igs', igs(ents, unit_flag=2, unit_name='MM'))

# 3. a 124-transformed surface, a chain of two: rotation by 90 degrees about z then a shift by
# (10, 20, 30) m: the unit square patch goes to x in [9, 10], y in [20, 21], z = 30
ents = [dict(type=124, params='1.,0.,0.,10.,0.,1.,0.,20.,0.,0.,1.,30.;'),       # DE 1
        dict(type=124, params='0.,-1.,0.,0.,1.,0.,0.,0.,0.,0.,1.,0.;', xform=1),  # DE 3
        plane(0.0, 0.0, 1.0, 1.0, xform=3)]                                       # DE 5
write('xform.igs', igs(ents))

# 4. 314 colours: a named one and an unnamed one
ents = [dict(type=314, params='100.,0.,0.,9HRED_PAINT;', status='00000200'),     # DE 1
        dict(type=314, params='0.,0.,100.;', status='00000200'),                  # DE 3
        plane(0.0, 0.0, 1.0, 1.0, colour=-1), plane(2.0, 0.0, 3.0, 1.0, colour=-3)]
write('colour.igs', igs(ents))

# 7. a slightly inconsistent knot vector: u knots 0 0 0.5 1 0.9999999999999, the last below the
# one before by 1e-13 (fixed with a warning); a degree-1 patch with 3 x 2 points
p = '2,1,1,1,0,0,1,0,0,0.,0.,0.5,1.,0.9999999999999,0.,0.,1.,1.,1.,1.,1.,1.,1.,1.,'
p += '0.,0.,0.,0.5,0.,0.,1.,0.,0.,0.,1.,0.,0.5,1.,0.,1.,1.,0.,0.,1.,0.,1.;'
write('knots_fix.igs', igs([dict(type=128, params=p)]))

# 8. blanked and dependent surfaces: three patches, one blanked (BB = 01), one physically
# dependent (DD = 01) and referenced by nothing: one face
write('blanked.igs', igs([plane(0.0, 0.0, 1.0, 1.0), plane(2.0, 0.0, 3.0, 1.0, status='01000000'),
                          plane(4.0, 0.0, 5.0, 1.0, status='00010000')]))

# 9. a B-rep: 186 -> 514 -> 510 face on a 2 x 1 m plane, a 508 loop of four edges of a 504 whose
# model-space curves are 110 lines between 502 vertices, no parameter-space curves (projected)
verts = [(0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (2.0, 1.0, 0.0), (0.0, 1.0, 0.0)]
ents = [plane(0.0, 0.0, 2.0, 1.0, status='00010000')]                            # DE 1
for k in range(4):                                                                # DE 3 5 7 9
    ents.append(line(verts[k], verts[(k + 1) % 4], status='00010000'))
ents.append(dict(type=502, form=1, status='00010000',                             # DE 11
                 params='4,' + ','.join('%r,%r,%r' % v for v in verts) + ';'))
ents.append(dict(type=504, form=1, status='00010000',                             # DE 13
                 params='4,' + ','.join('%d,11,%d,11,%d' % (3 + 2 * k, k + 1, (k + 1) % 4 + 1)
                                        for k in range(4)) + ';'))
ents.append(dict(type=508, form=1, status='00010000',                             # DE 15
                 params='4,' + ','.join('0,13,%d,1,0' % (k + 1) for k in range(4)) + ';'))
ents.append(dict(type=510, form=1, status='00010000', params='1,1,1,15;'))        # DE 17
ents.append(dict(type=514, form=1, status='00010000', params='1,17,1;'))          # DE 19
ents.append(dict(type=186, params='19,1,0;'))                                     # DE 21
write('brep.igs', igs(ents))

# 10. a 143 bounded surface on a 1 x 1 m plane: an outer 141 of four curves with both model-space
# (110) and parameter-space (110) forms, and a hole 141 with only a model-space 100 circle of
# radius 0.2 at (0.5, 0.5) (projected to parameter space)
sq = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 0.0), (0.0, 1.0, 0.0)]
ents = [plane(0.0, 0.0, 1.0, 1.0, status='00010000')]                            # DE 1
for k in range(4):                                                                # DE 3..17: model, param
    ents.append(line(sq[k], sq[(k + 1) % 4], status='00010000'))
    ents.append(line(sq[k], sq[(k + 1) % 4], status='00010500'))
ents.append(dict(type=141, status='00010000',                                     # DE 19
                 params='1,1,1,4,' + ','.join('%d,1,1,%d' % (3 + 4 * k, 5 + 4 * k) for k in range(4)) + ';'))
ents.append(dict(type=100, params='0.,0.5,0.5,0.7,0.5,0.7,0.5;', status='00010000'))  # DE 21
ents.append(dict(type=141, status='00010000', params='0,2,1,1,21,1,0;'))          # DE 23
ents.append(dict(type=143, params='1,1,2,23,19;'))                                # DE 25 (hole listed first)
write('bounded.igs', igs(ents))

# 11. a 144 whose outer 142 has only a model-space curve (CPTR): a 102 of four 110 lines around
# [10, 90] x [20, 80] mm on a 100 x 100 mm plate (unit mm): (u, v) in [0.1, 0.9] x [0.2, 0.8]
r = [(10.0, 20.0, 0.0), (90.0, 20.0, 0.0), (90.0, 80.0, 0.0), (10.0, 80.0, 0.0)]
ents = [plane(0.0, 0.0, 100.0, 100.0, status='00010000')]                        # DE 1
for k in range(4):                                                                # DE 3 5 7 9
    ents.append(line(r[k], r[(k + 1) % 4], status='00010000'))
ents.append(dict(type=102, params='4,3,5,7,9;', status='00010000'))               # DE 11
ents.append(dict(type=142, params='0,1,0,11,2;', status='00010000'))              # DE 13
ents.append(dict(type=144, params='1,1,0,13;'))                                   # DE 15
write('cptr.igs', igs(ents, unit_flag=2, unit_name='MM'))

# 12. an unsupported surface type (120 surface of revolution, never parsed) next to a 128
write('unsupported.igs', igs([dict(type=120, params='3,3,0.,1.;'), plane(0.0, 0.0, 1.0, 1.0)]))

# 13. a unit cube as a B-rep: 186 -> 514 -> six 510 faces on bilinear 128s, each with a 508 loop of
# four edges of one 504 edge list (model-space 110 lines between the 502's eight vertices, no
# parameter-space curves: projected).  Five surfaces have S_u x S_v outward; the x = 1 one is
# inward and its 514 orientation flag is 0 (the face is reversed).
def bilin(p00, p10, p01, p11, status='00010000'):
    p = '1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,'
    p += ','.join('%r,%r,%r' % q for q in (p00, p10, p01, p11)) + ',0.,1.,0.,1.;'
    return dict(type=128, params=p, status=status)


V = [(float(k & 1), float((k >> 1) & 1), float((k >> 2) & 1)) for k in range(8)]
E = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count('1') == 1]   # 12 edges
faces = []  # (p00, p10, p01, p11) as vertex indices, orientation flag
for axis in range(3):
    for c in range(2):
        b1, b2 = [x for x in range(3) if x != axis]
        def vid(i, j):
            return (c << axis) | (i << b1) | (j << b2)
        cyc = [vid(0, 0), vid(1, 0), vid(1, 1), vid(0, 1)]
        # S_u along b1, S_v along b2: (e_b1 x e_b2) is +e_axis when (b1, b2, axis) is cyclic
        plus = (b1, b2, axis) in ((0, 1, 2), (1, 2, 0), (2, 0, 1))
        outward = plus == (c == 1)
        uv = (vid(0, 0), vid(1, 0), vid(0, 1), vid(1, 1))
        vu = (vid(0, 0), vid(0, 1), vid(1, 0), vid(1, 1))   # u and v swapped: the normal turned over
        if axis == 0 and c == 1:   # inward on purpose, flag 0
            corners = (vu if outward else uv), 0
        else:
            corners = (uv if outward else vu), 1
        faces.append((corners[0], corners[1], cyc))
ents = [bilin(*[V[k] for k in f[0]]) for f in faces]                             # DE 1..11
ents += [line(V[a], V[b], status='00010000') for a, b in E]                       # DE 13..35
ents.append(dict(type=502, form=1, status='00010000',                             # DE 37
                 params='8,' + ','.join('%r,%r,%r' % v for v in V) + ';'))
ents.append(dict(type=504, form=1, status='00010000',                             # DE 39
                 params='12,' + ','.join('%d,37,%d,37,%d' % (13 + 2 * k, a + 1, b + 1) for k, (a, b) in enumerate(E))
                 + ';'))
for f in faces:                                                                   # DE 41..51
    cyc = f[2]
    idx = [E.index(tuple(sorted((cyc[k], cyc[(k + 1) % 4])))) + 1 for k in range(4)]
    ents.append(dict(type=508, form=1, status='00010000',
                     params='4,' + ','.join('0,39,%d,1,0' % i for i in idx) + ';'))
for k in range(6):                                                                # DE 53..63
    ents.append(dict(type=510, form=1, status='00010000', params='%d,1,1,%d;' % (1 + 2 * k, 41 + 2 * k)))
ents.append(dict(type=514, form=1, status='00010000',                             # DE 65
                 params='6,' + ','.join('%d,%d' % (53 + 2 * k, faces[k][1]) for k in range(6)) + ';'))
ents.append(dict(type=186, params='65,1,0;'))                                     # DE 67
write('cube_brep.igs', igs(ents))

# ---- malformed files ----
good = igs([plane(0.0, 0.0, 10.0, 5.0)], unit_flag=1, unit_name='IN')
# truncated: the file stops in the middle of a P record (no T section)
write('bad_truncated.igs', good[:-3] + [good[-3][:40]])
# missing T section (whole records)
write('bad_noterm.igs', good[:-1])
# bad section letter
write('bad_section.igs', good[:3] + [good[3][:72] + 'X' + good[3][73:]] + good[4:])
# NaN coefficient: a control point's y
write('bad_nan.igs', igs([plane(0.0, 'NaN', 10.0, 5.0)], unit_flag=1, unit_name='IN'))
# wrong parameter count: K1 = 3 (4 x 2 net) with the parameters of a 2 x 2 net
write('bad_count.igs', igs([dict(type=128, params=plane(0.0, 0.0, 1.0, 1.0)['params'].replace('1,1,1,1,', '3,1,1,1,', 1))]))
# bad DE pointer: a 144 whose surface pointer is DE 41 (there are 2 entries)
write('bad_depointer.igs', igs([plane(0.0, 0.0, 1.0, 1.0, status='00010000'), dict(type=144, params='41,0,0,0;')]))
# parameter data pointer into another entity's records (back pointer mismatch)
b = igs([plane(0.0, 0.0, 1.0, 1.0), plane(2.0, 0.0, 3.0, 1.0)])
write('bad_backptr.igs', [r[:8] + '%8d' % 1 + r[16:] if r[72] == 'D' and int(r[73:]) == 3 else r for r in b])
# Hollerith string longer than the Global section
write('bad_hollerith.igs', igs([plane(0.0, 0.0, 10.0, 5.0)], unit_flag=1, unit_name='IN', sender='999Htest'))
