"""Event-driven hard-sphere kernel, written once for every configuration.

This file is a *template*: :mod:`sim._build` copies it, with the block between the
``CONFIGURATION`` markers replaced, into one module per configuration (dimension,
boundary, effects). Numba treats module globals as compile-time constants, so a branch
on ``HOPPING`` or ``TYPES`` that is false is removed from the machine code, and loops
over ``range(DIM)`` are unrolled. Each generated module lives in its own file, so
``cache=True`` keeps one compiled copy per configuration and never mixes them up.

Algorithm (one scheduled event per particle, as in Smallenburg, arXiv:2201.01100):

* each particle keeps its earliest *collision candidate* (time, partner, partner's
  collision counter when predicted) and its next *cell crossing* (or wall reflection);
  its event time is the smaller of the two and sits in an indexed binary min-heap;
* a candidate is valid while the partner's collision counter is unchanged; an invalid
  event makes the particle re-predict against all 3^DIM neighbouring cells;
* a cell crossing keeps a still-valid candidate and only scans the layer of cells that
  just became adjacent;
* positions are updated lazily: particle i is at ``pos[i]`` at its own time ``tloc[i]``;
* particles at rest are never in the heap, so the cost follows the moving particles;
* the clock is re-based (an integer shift moved into ``fs[F_OFFSET]``) whenever the
  internal time exceeds ``fs[F_REBASE]``, so times keep ~1e-13 absolute precision at
  t ~ 1e7.

Units: lengths in particle diameters (diameter = 1), mass 1, time in the unit implied by
the velocities (the caller's unit; the scenes use t_c = 1/(v0 n^(1/d))).
"""
import numpy as np
from numba import njit

# ---- CONFIGURATION (replaced per build) ----
DIM = 2           # space dimension: 1, 2 or 3
WALLS = False     # reflecting walls at x = 0.5 and x = box - 0.5 (centre positions)
TYPES = False     # E/I particle types: E-E elastic, an E hit by an I becomes I
HOPPING = False   # remove particles that hop out of the plane (paper Sec. modifications)
LAW = 0           # restitution law: 0 step at delta, 1 power law with exponent chi
# ---- END CONFIGURATION ----

NNEIGH = 3 ** DIM
# Kernels run without Numba's reference-counted runtime (_nrt=False): with it, every
# call and array view paid an atomic incref/decref per array, which measured ~60% of the
# run time. Nothing here allocates; scratch arrays come from the caller.
KERNEL = dict(cache=True, _nrt=False)
INF = np.inf

# float scalars fs[...]
F_T = 0          # internal clock
F_OFFSET = 1     # absolute time = fs[F_OFFSET] + internal time
F_BOX = 2
F_R = 3          # coefficient of restitution
F_DELTA = 4      # velocity scale of the restitution law
F_CHI = 5        # exponent of the power-law restitution (LAW = 1)
F_REBASE = 6     # re-base the clock when the internal time exceeds this
F_KAPPA = 7      # hopping threshold
F_COLLAPSE_GAP = 8  # "rapid" collision: relative approach distance below this
NF = 9

# int scalars ist[...]
I_HSIZE = 0
I_NMOVING = 1
I_NCOLL = 2
I_NEVENTS = 3
I_NDELTA = 4      # collisions made elastic by the restitution law's low-velocity rule
I_NINVALID = 5
I_NCROSS = 6
I_NWALL = 7
I_STATUS = 8
I_NC = 9          # cells per dimension
I_HOPK = 10       # hopping test every this many collisions
I_NREMOVED = 11
I_COLLAPSE_I = 12 # particle that triggered the collapse guard
I_COLLAPSE_COUNT = 13
I_NREBASE = 14
I_NHOPTESTS = 15
I_HOPSCOPE = 16   # hopping schedule: 0 all moving particles every K collisions (paper),
                  # 1 each particle after every K-th of its own collisions
NI = 17

# flags
FL_MOVING = 1     # has moved (is in moving_ids)
FL_REMOVED = 2    # hopped out of the plane; no longer interacts
FL_TYPE_I = 4     # type I (inelastic) in the TYPES effect

# status codes
ST_RUNNING = 0
ST_REACHED = 1    # reached t_stop
ST_BUDGET = 2     # used the event budget of this call
ST_IDLE = 3       # nothing is moving: no event will ever happen
ST_COLLAPSE = 4   # inelastic collapse guard fired


# The event queue is a 4-ary min-heap with the keys stored beside the ids, so a sift
# reads contiguous memory: hkey[k] == ev_time[heap[k]] always (measured ~15% faster on
# the paper's scene than a binary heap reading keys through the ids).
@njit(**KERNEL)
def heap_up(heap, hkey, hpos, k, i, ki):
    """Place particle i with key ki at slot k and sift it up."""
    while k > 0:
        p = (k - 1) >> 2
        if hkey[p] <= ki:
            break
        j = heap[p]
        heap[k] = j
        hkey[k] = hkey[p]
        hpos[j] = k
        k = p
    heap[k] = i
    hkey[k] = ki
    hpos[i] = k


@njit(**KERNEL)
def heap_down(heap, hkey, hpos, k, i, ki, n):
    """Place particle i with key ki at slot k and sift it down (heap of size n)."""
    while True:
        c = 4 * k + 1
        if c >= n:
            break
        m = c
        km = hkey[c]
        e = c + 4
        if e > n:
            e = n
        for q in range(c + 1, e):
            if hkey[q] < km:
                km = hkey[q]
                m = q
        if km >= ki:
            break
        j = heap[m]
        heap[k] = j
        hkey[k] = km
        hpos[j] = k
        k = m
    heap[k] = i
    hkey[k] = ki
    hpos[i] = k


@njit(**KERNEL)
def heap_fix(heap, hkey, hpos, key, i, ist):
    """Restore heap order after key[i] changed; inserts i if absent."""
    ki = key[i]
    k = hpos[i]
    if k < 0:
        k = ist[I_HSIZE]
        ist[I_HSIZE] = k + 1
        heap_up(heap, hkey, hpos, k, i, ki)
        return
    if k > 0 and hkey[(k - 1) >> 2] > ki:
        heap_up(heap, hkey, hpos, k, i, ki)
    else:
        heap_down(heap, hkey, hpos, k, i, ki, ist[I_HSIZE])


@njit(**KERNEL)
def heap_remove(heap, hkey, hpos, i, ist):
    k = hpos[i]
    if k < 0:
        return
    n = ist[I_HSIZE] - 1
    ist[I_HSIZE] = n
    hpos[i] = -1
    if k == n:
        return
    last = heap[n]
    kl = hkey[n]
    if k > 0 and hkey[(k - 1) >> 2] > kl:
        heap_up(heap, hkey, hpos, k, last, kl)
    else:
        heap_down(heap, hkey, hpos, k, last, kl, n)


@njit(**KERNEL)
def advance(pos, vel, tloc, i, t):
    dt = t - tloc[i]
    if dt != 0.0:
        for k in range(DIM):
            pos[i, k] += vel[i, k] * dt
    tloc[i] = t


@njit(**KERNEL)
def pair_time(pos, vel, tloc, i, j, t, box):
    """Collision time of i (which is at time t) with j, or inf.

    Touching or overlapping pairs that approach collide at once (returns t): an overlap
    left by round-off is never allowed to grow.
    """
    half = 0.5 * box
    dtj = t - tloc[j]
    b = 0.0
    dr2 = 0.0
    dv2 = 0.0
    for k in range(DIM):
        dx = pos[j, k] + vel[j, k] * dtj - pos[i, k]
        if not WALLS:
            if dx > half:
                dx -= box
            elif dx < -half:
                dx += box
        dv = vel[j, k] - vel[i, k]
        b += dx * dv
        dr2 += dx * dx
        dv2 += dv * dv
    if b >= 0.0:
        return INF
    c = dr2 - 1.0
    if c <= 0.0:
        return t
    disc = b * b - dv2 * c
    if disc <= 0.0:
        return INF
    return t + c / (-b + np.sqrt(disc))


@njit(**KERNEL)
def neighbour_cell(cellc, i, table, row, nc):
    """Flat index of the cell at offset table[row] from particle i's cell, -1 if outside
    the walls. (A row index rather than a view: views would need the runtime.)"""
    c = 0
    stride = 1
    for k in range(DIM):
        q = cellc[i, k] + table[row, k]
        if WALLS:
            if q < 0 or q >= nc:
                return -1
        else:
            if q < 0:
                q += nc
            elif q >= nc:
                q -= nc
        c += q * stride
        stride *= nc
    return c


@njit(**KERNEL)
def scan_cell(pos, vel, tloc, i, t, box, c, cell_head, nxt, best_t, best_j):
    j = cell_head[c]
    while j >= 0:
        if j != i:
            tj = pair_time(pos, vel, tloc, i, j, t, box)
            if tj < best_t:
                best_t = tj
                best_j = j
        j = nxt[j]
    return best_t, best_j


@njit(**KERNEL)
def predict_cross(pos, vel, cellc, edges, i, t, nc, box):
    best = INF
    code = -1
    for k in range(DIM):
        v = vel[i, k]
        if v > 0.0:
            ck = cellc[i, k]
            if WALLS and ck == nc - 1:
                dt = (box - 0.5 - pos[i, k]) / v
                kc = 2 * DIM + 2 * k + 1
            else:
                dt = (edges[ck + 1] - pos[i, k]) / v
                kc = 2 * k + 1
        elif v < 0.0:
            ck = cellc[i, k]
            if WALLS and ck == 0:
                dt = (0.5 - pos[i, k]) / v
                kc = 2 * DIM + 2 * k
            else:
                dt = (edges[ck] - pos[i, k]) / v
                kc = 2 * k
        else:
            continue
        if dt < 0.0:
            dt = 0.0
        if dt < best:
            best = dt
            code = kc
    return t + best, code


@njit(**KERNEL)
def predict_full(pos, vel, tloc, ncoll, coll_time, coll_partner, coll_pcount,
                 cross_time, cross_code, ev_time, cellc, edges, cell_head, nxt,
                 offsets, i, t, nc, box):
    """Full prediction for particle i, which must be at time t."""
    best_t = INF
    best_j = -1
    for o in range(NNEIGH):
        c = neighbour_cell(cellc, i, offsets, o, nc)
        if c >= 0:
            best_t, best_j = scan_cell(pos, vel, tloc, i, t, box, c, cell_head, nxt,
                                       best_t, best_j)
    coll_time[i] = best_t
    coll_partner[i] = best_j
    if best_j >= 0:
        coll_pcount[i] = ncoll[best_j]
    ct, cc = predict_cross(pos, vel, cellc, edges, i, t, nc, box)
    cross_time[i] = ct
    cross_code[i] = cc
    ev_time[i] = best_t if best_t < ct else ct


@njit(**KERNEL)
def cell_unlink(i, c, cell_head, nxt, prv):
    p = prv[i]
    q = nxt[i]
    if p >= 0:
        nxt[p] = q
    else:
        cell_head[c] = q
    if q >= 0:
        prv[q] = p
    nxt[i] = -1
    prv[i] = -1


@njit(**KERNEL)
def cell_link(i, c, cell_head, nxt, prv):
    h = cell_head[c]
    nxt[i] = h
    prv[i] = -1
    if h >= 0:
        prv[h] = i
    cell_head[c] = i


@njit(**KERNEL)
def restitution(un, typ_i, typ_j, fs):
    """Coefficient of restitution for normal approach speed un > 0."""
    if TYPES:
        if typ_i == 0 and typ_j == 0:
            return 1.0
    r = fs[F_R]
    if LAW == 0:
        if un > fs[F_DELTA]:
            return r
        return 1.0
    # power law: 1 - r(u) = (1 - r) * min(1, (u / delta)^chi)
    x = un / fs[F_DELTA]
    if x >= 1.0:
        return r
    return 1.0 - (1.0 - r) * x ** fs[F_CHI]


@njit(**KERNEL)
def mark_moving(i, flags, moving_ids, ist):
    if not (flags[i] & FL_MOVING):
        flags[i] |= FL_MOVING
        moving_ids[ist[I_NMOVING]] = i
        ist[I_NMOVING] += 1


@njit(**KERNEL)
def collide(pos, vel, flags, i, j, fs, ist, n):
    """Apply the collision rule to the touching pair (i, j); returns the approach speed.
    `n` is scratch space of length >= DIM."""
    box = fs[F_BOX]
    half = 0.5 * box
    norm2 = 0.0
    for k in range(DIM):
        dx = pos[j, k] - pos[i, k]
        if not WALLS:
            if dx > half:
                dx -= box
            elif dx < -half:
                dx += box
        n[k] = dx
        norm2 += dx * dx
    inv = 1.0 / np.sqrt(norm2)
    un = 0.0
    for k in range(DIM):
        n[k] *= inv
        un += n[k] * (vel[i, k] - vel[j, k])
    if un <= 0.0:
        return 0.0
    ti = 0
    tj = 0
    if TYPES:
        ti = 1 if (flags[i] & FL_TYPE_I) else 0
        tj = 1 if (flags[j] & FL_TYPE_I) else 0
    r = restitution(un, ti, tj, fs)
    if r == 1.0 and fs[F_R] < 1.0:
        if not TYPES or ti + tj > 0:
            ist[I_NDELTA] += 1
    eps = 0.5 * (1.0 + r) * un
    for k in range(DIM):
        vel[i, k] -= eps * n[k]
        vel[j, k] += eps * n[k]
    if TYPES:
        if ti + tj == 1:            # an E hit by an I becomes I (write only on change)
            flags[i] |= FL_TYPE_I
            flags[j] |= FL_TYPE_I
    return un


@njit(**KERNEL)
def rebase(tloc, coll_time, cross_time, ev_time, last_coll, moving_ids, hkey, fs, ist):
    shift = np.floor(fs[F_T])
    for k in range(ist[I_HSIZE]):
        hkey[k] -= shift
    for m in range(ist[I_NMOVING]):
        i = moving_ids[m]
        tloc[i] -= shift
        coll_time[i] -= shift
        cross_time[i] -= shift
        ev_time[i] -= shift
        last_coll[i] -= shift
    fs[F_T] -= shift
    fs[F_OFFSET] += shift
    ist[I_NREBASE] += 1


@njit(**KERNEL)
def note_collision(i, t, gap, last_coll, rapid, ist, fs):
    """Inelastic-collapse guard: count consecutive collisions of i that closed almost no
    gap; return True when the count passes the limit."""
    if (t - last_coll[i]) * gap < fs[F_COLLAPSE_GAP]:
        rapid[i] += 1
    else:
        rapid[i] = 0
    last_coll[i] = t
    if rapid[i] > ist[I_COLLAPSE_COUNT]:
        ist[I_COLLAPSE_I] = i
        return True
    return False


@njit(**KERNEL)
def hop_decide(pos, vel, tloc, cellc, cell_head, nxt, offsets5, i, fs, ist, work, iwork):
    """True if particle i hops out of the plane now: it has >= 8 neighbours in the 3x3
    block of unit grid squares around it (its own square included, itself excluded) and
    (v - v_cm).v_cm_hat > kappa |v_cm|, v_cm the mean velocity of it and its neighbours
    (paper Sec. "Effect of ... three dimensional rim").

    Positions are synchronised to the current time without moving anybody. Cells have
    side >= 1 but the unit squares of the 3x3 block reach 2 diameters away, so the scan
    covers the 5^DIM block of cells. Scratch: work[>= 2 DIM] floats, iwork[>= DIM] ints.
    """
    t = fs[F_T]
    box = fs[F_BOX]
    half = 0.5 * box
    nc = ist[I_NC]
    dti = t - tloc[i]
    for k in range(DIM):
        x = pos[i, k] + vel[i, k] * dti
        work[k] = x                               # x_i
        iwork[k] = np.int64(np.floor(x))          # its grid square
        work[DIM + k] = vel[i, k]                 # running sum of velocities
    count = 0
    for o in range(offsets5.shape[0]):
        c = neighbour_cell(cellc, i, offsets5, o, nc)
        if c < 0:
            continue
        j = cell_head[c]
        while j >= 0:
            if j != i:
                dtj = t - tloc[j]
                inside = True
                for k in range(DIM):
                    d = pos[j, k] + vel[j, k] * dtj - work[k]
                    if not WALLS:
                        if d > half:
                            d -= box
                        elif d < -half:
                            d += box
                    gj = np.int64(np.floor(work[k] + d))
                    if gj < iwork[k] - 1 or gj > iwork[k] + 1:
                        inside = False
                        break
                if inside:
                    count += 1
                    for k in range(DIM):
                        work[DIM + k] += vel[j, k]
            j = nxt[j]
    if count < 8:
        return False
    vn = 0.0
    for k in range(DIM):
        work[DIM + k] /= count + 1
        vn += work[DIM + k] * work[DIM + k]
    vn = np.sqrt(vn)
    if vn == 0.0:
        return False
    lon = 0.0
    for k in range(DIM):
        lon += (vel[i, k] - work[DIM + k]) * work[DIM + k]
    return lon / vn > fs[F_KAPPA] * vn


@njit(**KERNEL)
def hop_remove(pos, vel, tloc, ncoll, cell_id, cell_head, nxt, prv, heap, hkey, hpos,
               flags, removed_ids, removed_time, i, fs, ist):
    t = fs[F_T]
    advance(pos, vel, tloc, i, t)
    cell_unlink(i, cell_id[i], cell_head, nxt, prv)
    heap_remove(heap, hkey, hpos, i, ist)
    flags[i] |= FL_REMOVED
    ncoll[i] += 1           # invalidates every candidate that names i
    removed_ids[ist[I_NREMOVED]] = i
    removed_time[ist[I_NREMOVED]] = t + fs[F_OFFSET]
    ist[I_NREMOVED] += 1


@njit(**KERNEL)
def hopping_test(pos, vel, tloc, ncoll, ev_time, cellc, cell_id, cell_head, nxt, prv,
                 heap, hkey, hpos, flags, moving_ids, removed_ids, removed_time, offsets5,
                 fs, ist, work, iwork):
    """The paper's schedule: test every moving particle at one instant (every K
    collisions in the system), then remove those that hop. Scratch iwork[>= N + DIM]."""
    ist[I_NHOPTESTS] += 1
    nd = 0
    for m in range(ist[I_NMOVING]):
        i = moving_ids[m]
        if flags[i] & FL_REMOVED:
            continue
        if hop_decide(pos, vel, tloc, cellc, cell_head, nxt, offsets5, i, fs, ist, work,
                      iwork):
            iwork[DIM + nd] = i
            nd += 1
    for q in range(nd):
        hop_remove(pos, vel, tloc, ncoll, cell_id, cell_head, nxt, prv, heap, hkey, hpos,
                   flags, removed_ids, removed_time, iwork[DIM + q], fs, ist)


@njit(**KERNEL)
def run(pos, vel, tloc, ncoll, coll_time, coll_partner, coll_pcount, cross_time,
        cross_code, ev_time, cellc, cell_id, cell_head, nxt, prv, heap, hkey, hpos, flags,
        moving_ids, last_coll, rapid, removed_ids, removed_time, edges, offsets,
        layer_offsets, offsets5, fs, ist, work, iwork, t_stop, max_events):
    """Process events until the next one lies beyond absolute time t_stop, or until
    max_events events were processed. Returns the status code (also in ist[I_STATUS]).

    The trajectory does not depend on where a run is split into calls.
    """
    nc = ist[I_NC]
    box = fs[F_BOX]
    nlayer = layer_offsets.shape[0] // (2 * DIM)
    hopk = ist[I_HOPK]
    stop_local = t_stop - fs[F_OFFSET]
    done = 0
    status = ST_RUNNING
    while True:
        if ist[I_HSIZE] == 0:
            status = ST_IDLE
            break
        i = heap[0]
        t = ev_time[i]
        if t == INF:
            status = ST_IDLE
            break
        if t > stop_local:
            status = ST_REACHED
            break
        if done >= max_events:
            status = ST_BUDGET
            break
        done += 1
        ist[I_NEVENTS] += 1
        if t > fs[F_T]:
            fs[F_T] = t
        if fs[F_T] > fs[F_REBASE]:
            rebase(tloc, coll_time, cross_time, ev_time, last_coll, moving_ids, hkey, fs,
                   ist)
            stop_local = t_stop - fs[F_OFFSET]
            t = ev_time[i]
        if coll_time[i] <= cross_time[i]:
            j = coll_partner[i]
            advance(pos, vel, tloc, i, t)
            if ncoll[j] != coll_pcount[i]:
                ist[I_NINVALID] += 1
                predict_full(pos, vel, tloc, ncoll, coll_time, coll_partner,
                             coll_pcount, cross_time, cross_code, ev_time, cellc,
                             edges, cell_head, nxt, offsets, i, t, nc, box)
                heap_fix(heap, hkey, hpos, ev_time, i, ist)
                continue
            advance(pos, vel, tloc, j, t)
            un = collide(pos, vel, flags, i, j, fs, ist, work)
            ncoll[i] += 1
            ncoll[j] += 1
            ist[I_NCOLL] += 1
            mark_moving(j, flags, moving_ids, ist)
            if note_collision(i, t, un, last_coll, rapid, ist, fs) or \
                    note_collision(j, t, un, last_coll, rapid, ist, fs):
                predict_full(pos, vel, tloc, ncoll, coll_time, coll_partner,
                             coll_pcount, cross_time, cross_code, ev_time, cellc,
                             edges, cell_head, nxt, offsets, i, t, nc, box)
                heap_fix(heap, hkey, hpos, ev_time, i, ist)
                status = ST_COLLAPSE
                break
            predict_full(pos, vel, tloc, ncoll, coll_time, coll_partner, coll_pcount,
                         cross_time, cross_code, ev_time, cellc, edges, cell_head, nxt,
                         offsets, i, t, nc, box)
            heap_fix(heap, hkey, hpos, ev_time, i, ist)
            predict_full(pos, vel, tloc, ncoll, coll_time, coll_partner, coll_pcount,
                         cross_time, cross_code, ev_time, cellc, edges, cell_head, nxt,
                         offsets, j, t, nc, box)
            heap_fix(heap, hkey, hpos, ev_time, j, ist)
            if HOPPING:
                if ist[I_HOPSCOPE] == 0:
                    if ist[I_NCOLL] % hopk == 0:
                        hopping_test(pos, vel, tloc, ncoll, ev_time, cellc, cell_id,
                                     cell_head, nxt, prv, heap, hkey, hpos, flags,
                                     moving_ids, removed_ids, removed_time, offsets5, fs,
                                     ist, work, iwork)
                else:
                    # per-particle schedule: test a particle after every K-th of its
                    # own collisions (cost O(1) per collision, not O(N_moving))
                    for p in (i, j):
                        if ncoll[p] % hopk == 0 and not (flags[p] & FL_REMOVED):
                            ist[I_NHOPTESTS] += 1
                            if hop_decide(pos, vel, tloc, cellc, cell_head, nxt,
                                          offsets5, p, fs, ist, work, iwork):
                                hop_remove(pos, vel, tloc, ncoll, cell_id, cell_head,
                                           nxt, prv, heap, hkey, hpos, flags,
                                           removed_ids, removed_time, p, fs, ist)
            continue
        # cell crossing or wall reflection
        code = cross_code[i]
        advance(pos, vel, tloc, i, t)
        if WALLS and code >= 2 * DIM:
            k = (code - 2 * DIM) >> 1
            vel[i, k] = -vel[i, k]
            ncoll[i] += 1
            ist[I_NWALL] += 1
            predict_full(pos, vel, tloc, ncoll, coll_time, coll_partner, coll_pcount,
                         cross_time, cross_code, ev_time, cellc, edges, cell_head, nxt,
                         offsets, i, t, nc, box)
            heap_fix(heap, hkey, hpos, ev_time, i, ist)
            continue
        ist[I_NCROSS] += 1
        k = code >> 1
        step = 1 if (code & 1) else -1
        q = cellc[i, k] + step
        if not WALLS:
            if q >= nc:
                q = 0
                pos[i, k] -= box
            elif q < 0:
                q = nc - 1
                pos[i, k] += box
        cellc[i, k] = q
        cell_unlink(i, cell_id[i], cell_head, nxt, prv)
        cnew = 0
        stride = 1
        for kk in range(DIM):
            cnew += cellc[i, kk] * stride
            stride *= nc
        cell_id[i] = cnew
        cell_link(i, cnew, cell_head, nxt, prv)
        jc = coll_partner[i]
        if jc < 0 or ncoll[jc] == coll_pcount[i]:
            # the old candidate still stands; only the new layer of cells is unseen
            best_t = coll_time[i]
            best_j = jc
            for o in range(nlayer):
                c = neighbour_cell(cellc, i, layer_offsets, code * nlayer + o, nc)
                if c >= 0:
                    best_t, best_j = scan_cell(pos, vel, tloc, i, t, box, c,
                                               cell_head, nxt, best_t, best_j)
            if best_j != jc:
                coll_partner[i] = best_j
                coll_pcount[i] = ncoll[best_j]
            coll_time[i] = best_t
            ct, cc = predict_cross(pos, vel, cellc, edges, i, t, nc, box)
            cross_time[i] = ct
            cross_code[i] = cc
            ev_time[i] = best_t if best_t < ct else ct
        else:
            predict_full(pos, vel, tloc, ncoll, coll_time, coll_partner, coll_pcount,
                         cross_time, cross_code, ev_time, cellc, edges, cell_head, nxt,
                         offsets, i, t, nc, box)
        heap_fix(heap, hkey, hpos, ev_time, i, ist)
    ist[I_STATUS] = status
    return status


@njit(**KERNEL)
def setup(pos, vel, tloc, ncoll, coll_time, coll_partner, coll_pcount, cross_time,
          cross_code, ev_time, cellc, cell_id, cell_head, nxt, prv, heap, hkey, hpos,
          flags, moving_ids, edges, offsets, fs, ist):
    """Build cell lists, mark moving particles and schedule their first events."""
    n = pos.shape[0]
    nc = ist[I_NC]
    box = fs[F_BOX]
    t = fs[F_T]
    for c in range(cell_head.shape[0]):
        cell_head[c] = -1
    for i in range(n):
        nxt[i] = -1
        prv[i] = -1
        hpos[i] = -1
        tloc[i] = t
        coll_time[i] = INF
        cross_time[i] = INF
        ev_time[i] = INF
        coll_partner[i] = -1
        cross_code[i] = -1
        if flags[i] & FL_REMOVED:
            continue
        for k in range(DIM):
            q = np.int64(np.floor(pos[i, k] / box * nc))
            if q < 0:
                q = 0
            elif q >= nc:
                q = nc - 1
            # keep the nominal cell consistent with the edges table
            while q > 0 and pos[i, k] < edges[q]:
                q -= 1
            while q < nc - 1 and pos[i, k] >= edges[q + 1]:
                q += 1
            cellc[i, k] = q
        c = 0
        stride = 1
        for k in range(DIM):
            c += cellc[i, k] * stride
            stride *= nc
        cell_id[i] = c
        cell_link(i, c, cell_head, nxt, prv)
    ist[I_HSIZE] = 0
    for i in range(n):
        if flags[i] & FL_REMOVED:
            continue
        moving = False
        for k in range(DIM):
            if vel[i, k] != 0.0:
                moving = True
        if moving:
            mark_moving(i, flags, moving_ids, ist)
    for m in range(ist[I_NMOVING]):
        i = moving_ids[m]
        if flags[i] & FL_REMOVED:
            continue
        predict_full(pos, vel, tloc, ncoll, coll_time, coll_partner, coll_pcount,
                     cross_time, cross_code, ev_time, cellc, edges, cell_head, nxt,
                     offsets, i, t, nc, box)
        heap_fix(heap, hkey, hpos, ev_time, i, ist)


@njit(cache=True)
def positions_at(pos, vel, tloc, fs, t_abs, box_wrap):
    """Positions of all particles at absolute time t_abs (no state is changed)."""
    n = pos.shape[0]
    out = np.empty((n, DIM))
    t = t_abs - fs[F_OFFSET]
    box = fs[F_BOX]
    for i in range(n):
        dt = t - tloc[i]
        for k in range(DIM):
            x = pos[i, k] + vel[i, k] * dt
            if box_wrap:
                x = x - box * np.floor(x / box)
                if x >= box:
                    x -= box
            out[i, k] = x
    return out
