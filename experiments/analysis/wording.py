#!/usr/bin/python3
"""Counted nouns and the incomplete-run note, worded the same in every figure and table."""
from __future__ import annotations


def plural(n: int, noun: str, nouns: str | None = None) -> str:
    """"1 seed", "0 seeds", "3 seeds"; nouns for an irregular plural."""
    return f"{n} {noun if n == 1 else (nouns or noun + 's')}"


def count_range(counts, noun: str) -> str:
    """"10 seeds" when every count is the same, "1-3 seeds" otherwise."""
    counts = list(counts)
    if not counts:
        return plural(0, noun)
    lo, hi = min(counts), max(counts)
    return plural(lo, noun) if lo == hi else f"{lo}-{hi} {noun}s"


def incomplete_note(k: int, n: int) -> str:
    """"1 of 10 runs incomplete"; empty when every run is complete."""
    if k == 0:
        return ""
    return f"{k} of {plural(n, 'run')} incomplete"
