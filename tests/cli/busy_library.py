"""`reachdb import` into a library another writer holds: exit 4 (busy), one line.
   /usr/bin/python3 busy_library.py REACHDB WORK"""
import os
import shutil
import sqlite3
import subprocess
import sys

EXE, WORK = sys.argv[1:3]
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
lib = os.path.join(WORK, "library.db")
clips = [os.path.join(WORK, "a.bvh"), os.path.join(WORK, "b.bvh")]
subprocess.run([EXE, "skeleton", "--height", "1.7", "-o", clips[0]], check=True)
subprocess.run([EXE, "skeleton", "--height", "1.8", "-o", clips[1]], check=True)
subprocess.run([EXE, "import", lib, clips[0]], check=True, capture_output=True)

writer = sqlite3.connect(lib, isolation_level=None)
writer.execute("BEGIN IMMEDIATE")  # the other writer: holds the write lock until the end
p = subprocess.run([EXE, "import", lib, clips[1]], capture_output=True, text=True)
writer.execute("ROLLBACK")
writer.close()
text = p.stdout + p.stderr
if p.returncode != 4 or not text.startswith("reachdb: ") or text.count("\n") != 1:
    print("FAIL: import into a held library: exit %d, expected 4\n%s" % (p.returncode, text))
    sys.exit(1)
print("ok: exit 4: " + text.strip())
