// What the Node checks of reachdb's files share: one line per check, with
// "FAILED " in front of a failed one (CTest's FAIL_REGULAR_EXPRESSION), the
// count of failed checks, and a command's stdout.
import { execFileSync } from 'node:child_process';

let failed = 0;

export function check(ok, message) {
  console.log(`${ok ? '' : 'FAILED '}${message}`);
  if (!ok) ++failed;
}

export function failures() {
  return failed;
}

export function run(exe, args) {
  return execFileSync(exe, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
}
