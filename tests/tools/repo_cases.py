"""The repository's case files for the CLI tests, and which of them can run here."""
import glob, json, os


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
