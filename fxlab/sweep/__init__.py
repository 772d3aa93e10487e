"""Sweeps (wedges): an effect rendered over a grid of values into a contact sheet, a page and a manifest."""
