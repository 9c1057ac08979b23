"""Lockstep conductor, batch (in-process) engine and graph launcher."""
