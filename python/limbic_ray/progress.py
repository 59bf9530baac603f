"""One line per finished run: what finished, the counts, and an estimate of the time left."""

import time


class Progress:
    def __init__(self, total: int, out=print):
        self.total = total
        self.done = 0
        self.failed = 0
        self.start = time.time()
        self.out = out

    def line(self, what: str, running: int, ok: bool = True) -> str:
        if ok:
            self.done += 1
        else:
            self.failed += 1
        finished = self.done + self.failed
        elapsed = time.time() - self.start
        left = self.total - finished
        # Runs finish in waves of `running`; the mean time per finished run so far predicts
        # the rest.
        eta = elapsed / finished * left if finished else float("nan")
        text = (
            f"[{finished}/{self.total}] {what}: done {self.done}, running {running}, "
            f"failed {self.failed}, elapsed {elapsed:.0f} s, about {eta:.0f} s left"
        )
        self.out(text, flush=True) if self.out is print else self.out(text)
        return text
