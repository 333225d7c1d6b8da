"""What the CLI tests share: named checks printed as they run, the vkd runner, a scratch folder,
and the repository's case files (with which of them can run here)."""
import glob, json, os, subprocess, sys, tempfile


class CliTest:
    """A test's checks: check() prints `ok` or `FAIL` and a name; finish() exits 1 if any failed."""

    def __init__(self, vkd):
        self.vkd = vkd
        self.tmp = tempfile.mkdtemp()
        self.failures = []

    def check(self, name, cond, detail=''):
        print(('ok   ' if cond else 'FAIL ') + name + ((': ' + str(detail)) if detail and not cond else ''), flush=True)
        if not cond:
            self.failures.append(name)

    def run(self, *args, timeout=600):
        return subprocess.run([self.vkd] + [str(a) for a in args], capture_output=True, text=True, timeout=timeout)

    def path(self, name):
        return os.path.join(self.tmp, name)

    def finish(self):
        print('%d failed' % len(self.failures))
        sys.exit(1 if self.failures else 0)


def repository_cases(src, stiff=True):
    """cases/*/case.json (and cases/stiff/*.json), sorted."""
    cases = sorted(glob.glob(os.path.join(src, 'cases', '*', 'case.json')))
    return cases + (sorted(glob.glob(os.path.join(src, 'cases', 'stiff', '*.json'))) if stiff else [])


def has_mesh(case_path, src):
    """False (and says so) for a case whose mesh file is not there (the shared scenes, outside the clone)."""
    c = json.load(open(case_path))
    f = c['scene'].get('file')
    if f and not os.path.exists(os.path.join(os.path.dirname(case_path), f)):
        print('skip %s: its mesh %s is not there' % (os.path.relpath(case_path, src), f))
        return False
    return True
