#!/usr/bin/env python3
"""ctest: vkd's VTK domains, checked by the real ParaView (pvpython), on cases/occlusion.

  paraview_domains_test.py integrals VKD SRC WORK   ParaView's IntegrateVariables area of every
      domain file vs vkd's exact areas (1e-9 relative), the sum of kernel_integral read back by
      ParaView vs the exact factors (1e-12 relative); expected values from
      `vkd factor --method exact --digits 30` (a code path independent of the VTK files) and,
      for query 0, from closed forms (occlusion_closed_form.py), which vkd factor must match too.
  paraview_domains_test.py screenshot VKD SRC WORK  tools/paraview/open_domains.py headless
      (under an Xvfb it starts itself, -displayfd) writes a PNG that exists and has more than one colour.
Exit 0 pass, 1 fail, 77 skipped (ParaView cannot run here: the reason is printed)."""
import contextlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
from decimal import Decimal, getcontext
from fractions import Fraction

getcontext().prec = 50
SKIP = 77
failures = []


def check(name, ok, detail=''):
    print('%-4s %s%s' % ('ok' if ok else 'FAIL', name, ('  ' + detail) if detail else ''))
    if not ok:
        failures.append(name)


def rel(a, b):
    a, b = Decimal(repr(a)) if isinstance(a, float) else Decimal(a), Decimal(b)
    if b == 0:
        return abs(a)
    return abs(a - b) / abs(b)


def run(args, **kw):
    r = subprocess.run(args, capture_output=True, text=True, timeout=900, **kw)
    if r.returncode != 0:
        print('command failed (exit %d): %s\n%s%s' % (r.returncode, ' '.join(args), r.stdout[-2000:], r.stderr[-4000:]))
        sys.exit(1)
    return r.stdout


def frac_dec(s):
    f = Fraction(s)
    return Decimal(f.numerator) / Decimal(f.denominator)


def integrals(vkd, src, work, pvpython):
    case = os.path.join(src, 'cases', 'occlusion', 'case.json')
    exact = json.loads(run([vkd, 'factor', case, '--method', 'exact', '--digits', '30']), parse_float=Decimal)
    closed = json.loads(run([sys.executable, os.path.join(src, 'tests', 'tools', 'occlusion_closed_form.py')]))
    out = os.path.join(work, 'domains')
    shutil.rmtree(out, ignore_errors=True)
    run([vkd, 'domains', case, '--out', out])
    pv = json.loads(run([pvpython, os.path.join(src, 'tests', 'tools', 'paraview_measure.py'), 'files', out]).splitlines()[-1])

    # The exact reference against the closed forms (query 0): 30 digits agree.
    q0 = exact['queries'][0]
    cf = {'full': frac_dec(closed['full']), 'observer': frac_dec(closed['observer']),
          'ancestors': [frac_dec(v) for v in closed['ancestors']]}
    cfa = {'full': frac_dec(closed['area']['full']), 'observer': frac_dec(closed['area']['observer']),
           'ancestors': [frac_dec(v) for v in closed['area']['ancestors']]}
    worst = max([rel(q0['full'], cf['full']), rel(q0['observer'], cf['observer'])] +
                [rel(a, b) for a, b in zip(q0['ancestors'], cf['ancestors'])] +
                [rel(q0['area']['full'], cfa['full']), rel(q0['area']['observer'], cfa['observer'])] +
                [rel(a, b) for a, b in zip(q0['area']['ancestors'], cfa['ancestors'])])
    check('vkd factor --digits 30 equals the closed forms of query 0 (1e-28)', worst <= Decimal('1e-28') and
          len(q0['ancestors']) == len(cf['ancestors']), 'worst rel %.2e' % worst)

    worst_area, worst_factor = Decimal(0), Decimal(0)
    for qi, q in enumerate(exact['queries']):
        name = 'query-%d' % qi
        if name not in pv:
            check('%s written and read by ParaView' % name, False)
            continue
        got = pv[name]
        blocks = got['blocks']
        nanc = len(q['ancestors'])
        want_blocks = ['box', 'clipped', 'observer', 'hidden'] + ['ancestor-%d' % j for j in range(nanc)] + ['points', 'scene']
        check('%s.vtm names box, clipped, observer, hidden, %d ancestors, points, scene; ParaView reads %d blocks'
              % (name, nanc, got['vtm_blocks']), sorted(blocks) == sorted(want_blocks) and got['vtm_blocks'] == len(want_blocks))
        check('%s: every file has Float64 points' % name, all(b['points_float64'] for b in blocks.values()))
        expect = {'clipped': (q['area']['full'], q['full']),
                  'observer': (q['area']['observer'], q['observer']),
                  'hidden': (q['area']['full'] - q['area']['observer'], q['full'] - q['observer'])}
        for j in range(nanc):
            expect['ancestor-%d' % j] = (q['area']['ancestors'][j], q['ancestors'][j])
        if qi == 0:  # the closed forms too
            cfx = {'clipped': (cfa['full'], cf['full']), 'observer': (cfa['observer'], cf['observer']),
                   'hidden': (frac_dec(closed['area']['hidden']), frac_dec(closed['hidden']))}
            for j in range(nanc):
                cfx['ancestor-%d' % j] = (cfa['ancestors'][j], cf['ancestors'][j])
        for b, (area, factor) in expect.items():
            m = blocks.get(b)
            if m is None:
                continue
            ra, rf = rel(m['paraview_area'], area), rel(m['kernel_integral_sum'], factor)
            worst_area, worst_factor = max(worst_area, ra), max(worst_factor, rf)
            check('%s/%s.vtp: ParaView area %.17g vs exact %s (rel %.1e <= 1e-9)' % (name, b, m['paraview_area'], area, ra),
                  ra <= Decimal('1e-9'))
            check('%s/%s.vtp: sum of kernel_integral %.17g vs exact factor %s (rel %.1e <= 1e-12)'
                  % (name, b, m['kernel_integral_sum'], factor, rf), rf <= Decimal('1e-12'))
            if qi == 0:
                ca, cfv = cfx[b]
                rca, rcf = rel(m['paraview_area'], ca), rel(m['kernel_integral_sum'], cfv)
                check('%s/%s.vtp vs closed form: area rel %.1e, factor rel %.1e' % (name, b, rca, rcf),
                      rca <= Decimal('1e-9') and rcf <= Decimal('1e-12'))
            check('%s/%s.vtp: has cells' % (name, b), m['cells'] > 0 or Decimal(area) == 0, '%d cells' % m['cells'])
    print('worst relative error: ParaView area %.2e, kernel_integral sum %.2e' % (worst_area, worst_factor))


def wait_ready(number, proc, timeout=120):
    """Waits until the X server on display `number` completes an X11 connection setup (the
    12-byte setup request, answered by a reply whose first byte is 1): -displayfd reports the
    number when the server listens, which can be before it answers under load."""
    import socket
    import struct
    import time
    t0 = time.time()
    while True:
        if proc.poll() is not None:
            raise RuntimeError('Xvfb exited (%s) before it accepted a connection' % proc.returncode)
        try:
            with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as so:
                so.settimeout(30)
                so.connect('/tmp/.X11-unix/X' + number)
                so.sendall(struct.pack('<cxHHHHxx', b'l', 11, 0, 0, 0))
                if so.recv(1) == b'\x01':
                    return
        except OSError:
            pass
        if time.time() - t0 > timeout:
            raise RuntimeError('X server :%s did not accept a connection within %d s' % (number, timeout))
        time.sleep(0.1)


@contextlib.contextmanager
def xserver(xvfb_bin):
    """Starts Xvfb on a display it chooses (-displayfd), waits until it is ready, yields ':N' and
    stops that very process (by the pid it started) afterwards."""
    rfd, wfd = os.pipe()
    log = tempfile.TemporaryFile()
    # -noreset: an X server by default regenerates itself when its last client disconnects, and a
    # connection made during that reset fails; pvpython opens and closes a display (a capability
    # check) before it opens the one it renders to, so under load it hit the reset ("bad X server
    # connection"), with xvfb-run as well. This was the screenshot test's flakiness.
    proc = subprocess.Popen([xvfb_bin, '-displayfd', str(wfd), '-noreset', '-screen', '0', '1280x1024x24',
                             '-nolisten', 'tcp'],
                            pass_fds=(wfd,), stdout=subprocess.DEVNULL, stderr=log)
    os.close(wfd)
    try:
        with os.fdopen(rfd) as f:
            number = f.readline().strip()  # blocks until the server is up (or has exited: empty)
        if not number:
            proc.wait(timeout=30)
            log.seek(0)
            err = log.read().decode(errors='replace')
            raise RuntimeError('Xvfb did not start: %s' % err.strip()[-500:])
        wait_ready(number, proc)
        yield ':' + number, proc, log
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        log.close()


def screenshot(vkd, src, work, pvpython):
    xvfb_bin = shutil.which('Xvfb')
    if xvfb_bin is None:
        print('SKIP: Xvfb not found (Debian\'s ParaView renders through X only; install xvfb: tools/setup)')
        sys.exit(SKIP)
    case = os.path.join(src, 'cases', 'occlusion', 'case.json')
    out = os.path.join(work, 'domains-shot')
    shutil.rmtree(out, ignore_errors=True)
    run([vkd, 'domains', case, '--out', out])
    script = os.path.join(src, 'tools', 'paraview', 'open_domains.py')
    measure = os.path.join(src, 'tests', 'tools', 'paraview_measure.py')
    for vtm, show in (('query-0.vtm', 'observer'), ('query-1.vtm', 'ancestor-0')):
        png = os.path.join(work, vtm.replace('.vtm', '-%s.png' % show))
        if os.path.exists(png):
            os.remove(png)
        # Our own X server: Xvfb -displayfd picks a free display itself and writes its number only
        # once it accepts connections, so there is no race for a display number and no fixed wait
        # (xvfb-run -a raced other X tests for the display and gave up under load).
        args = [pvpython, script, os.path.join(out, vtm), '--show', show, '--screenshot', png]
        with xserver(xvfb_bin) as (display, xproc, xlog):
            env = dict(os.environ, DISPLAY=display)
            r = subprocess.run(args, capture_output=True, text=True, timeout=900, env=env)
            if r.returncode != 0:
                xlog.seek(0)
                print('X server %s: %s; its log: %s' % (display, 'running' if xproc.poll() is None else
                      'exited %s' % xproc.returncode, xlog.read().decode(errors='replace')[-2000:]))
        if r.returncode != 0:
            print('open_domains.py failed (exit %d):\n%s' % (r.returncode, r.stderr[-4000:]))
        check('%s: screenshot written' % png, os.path.isfile(png) and os.path.getsize(png) > 0)
        if os.path.isfile(png):
            m = json.loads(run([pvpython, measure, 'png', png]).splitlines()[-1])
            check('%s: %dx%d, %d colours (> 1: not blank)' % (os.path.basename(png), m['width'], m['height'], m['colours']),
                  m['colours'] > 1 and m['width'] > 0)
    # bad input: one line, exit 2
    r = subprocess.run([pvpython, script, os.path.join(out, 'missing.vtm')], capture_output=True, text=True, timeout=300)
    check('open_domains.py on a missing file: exit 2 and a message', r.returncode == 2 and 'missing.vtm' in r.stderr,
          'exit %d' % r.returncode)


def main():
    mode, vkd, src, work = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    pvpython = shutil.which('pvpython')
    if pvpython is None:
        print('SKIP: pvpython not found (install python3-paraview: tools/setup)')
        sys.exit(SKIP)
    {'integrals': integrals, 'screenshot': screenshot}[mode](vkd, src, work, pvpython)
    if failures:
        print('%d check(s) failed' % len(failures))
        sys.exit(1)
    print('all checks passed')


if __name__ == '__main__':
    main()
