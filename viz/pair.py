"""A wheel/rail pair over lateral shifts as a .rrd recording (``tcontact profiles --rrd``).

One step of the ``shift`` sequence timeline per shift (step k is the k-th shift, its value
in mm in the label of the first contact point), each with the pair in the track frame and
its contact points (:func:`tcontact.viz.profiles.log_contact_search`).
"""

from __future__ import annotations

from pathlib import Path

import rerun as rr

from .profiles import log_contact_search
from .recording import APPLICATION_ID, prepare_rrd_path


def write_pair_rrd(path, shifts, searches, *, application_id: str = APPLICATION_ID) -> Path:
    """Write the contact searches (one per shift [m], None where there was no contact) to ``path``."""
    path = prepare_rrd_path(path)
    rec = rr.RecordingStream(application_id)
    rec.save(path)
    try:
        for step, (shift, search) in enumerate(zip(shifts, searches)):
            if search is None:
                continue
            rec.set_time("shift", sequence=step)
            rec.log("shift_mm", rr.TextDocument(f"shift {shift * 1e3:+.3f} mm"))
            log_contact_search(search, rec, static=False)
        rec.flush()
    finally:
        rec.disconnect()
    return path
