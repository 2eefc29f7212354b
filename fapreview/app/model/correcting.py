"""The experts' loop after the rules (the paper: "the profiles derived by the presented system have
to be animated for testing and correction purposes; the final profiles are those that are
approved by experts"): open the editor on what is on screen or on a profile of the archetype
library, store the correction as a revision through the store port, and say where a candidate
comes from (its lineage). Qt-free.
"""

from __future__ import annotations

from typing import Any

from ...core.correction import CorrectionError
from ...core.errors import FapreviewError
from ...core.sampling import DEFAULT_SIGMA_DIVISOR
from .context import find_profile
from .controller import ReviewController
from .editor import Editor, EditSource
from .ports import CandidateItem, LineageStep, sample_keys

#: Samples drawn for a revision of a candidate that had none.
REVISION_SAMPLES = 9


class Corrections:
    """Opening, saving and tracing corrections over the controller's store and library."""

    def __init__(self, controller: ReviewController) -> None:
        self.controller = controller
        self.sigma_divisor = DEFAULT_SIGMA_DIVISOR
        self.seed: int | None = None  # None: fresh samples (the store draws a seed)
        #: lineages read, by candidate, and the store they came from: a stored candidate's
        #: lineage never changes (revisions are append-only), so each is read once, not per move
        self._lineages: dict[Any, list[LineageStep]] = {}
        self._lineage_store: object | None = None

    # -- opening -----------------------------------------------------------------------------

    def for_current(self) -> Editor:
        """An editor on the candidate on screen, with its sample's values when one is shown."""
        c = self.controller
        cand, target = c.current_candidate, c.current_target
        if cand is None or target is None:
            raise FapreviewError("nothing to correct yet: generate candidates first, or correct "
                                 "a profile of the library")
        sample = c.current_sample
        label = cand.label + (f", sample {sample.index + 1}" if sample is not None else "")
        source = EditSource("candidate", label, dict(cand.faps),
                            None if sample is None else dict(sample.values), target)
        return Editor(source, c.display.cannot_show)

    def profile_names(self) -> list[str]:
        """Every profile of the controller's library (corrected ones included, once the library
        is reloaded after a correction)."""
        return [p.name for p in self.controller.library.all_profiles()]

    def for_profile(self, name: str) -> Editor:
        """An editor on a library profile (the face shows its range centres)."""
        profile = find_profile(self.controller.library, name)
        if profile is None:
            raise FapreviewError(f"the library has no profile {name!r}")
        source = EditSource("archetype", profile.name, dict(profile.faps), None,
                            profile_name=profile.name)
        return Editor(source, self.controller.display.cannot_show)

    # -- saving ------------------------------------------------------------------------------

    def save(self, editor: Editor) -> Any:
        """Store the correction: a revision of the candidate (the controller moves to it) or a
        corrected library profile (the library reloads). Nothing is stored when the core refuses
        the correction; its message is raised. The new candidate's id or profile's name."""
        c = self.controller
        store = c.require_store()
        if c.reviewer is None:
            raise FapreviewError("choose a reviewer first (File > Reviewer...): a correction is "
                                 "recorded under a name")
        problem = editor.check()
        if problem:
            raise CorrectionError(problem)
        correction = editor.correction()
        source = editor.source
        if source.kind == "archetype":
            assert source.profile_name is not None
            profile = find_profile(c.library, source.profile_name)
            if profile is None:
                raise FapreviewError(f"the library has no profile {source.profile_name!r} any more")
            name = store.correct_archetype(c.reviewer, profile, correction)
            c.reload_library()
            return name
        assert source.target is not None
        parent = c.candidate(source.target[0])
        samples = len(parent.samples) if parent is not None and parent.samples else REVISION_SAMPLES
        new_id = store.revise(c.reviewer, source.target, correction, samples=samples,
                              seed=self.seed, sigma_divisor=self.sigma_divisor)
        c.reload()
        new = c.candidate(new_id)
        if new is not None:
            c.go_to(sample_keys([new])[0])
        return new_id

    # -- lineage -----------------------------------------------------------------------------

    def lineage(self, candidate_id: Any) -> list[LineageStep]:
        """The chain from the rules' candidate to this one; empty when the store cannot say."""
        store = self.controller.store
        if store is None or self.controller.session.link.down is not None:
            return []
        if store is not self._lineage_store:
            self._lineages, self._lineage_store = {}, store
        if candidate_id not in self._lineages:
            try:
                self._lineages[candidate_id] = list(store.lineage(candidate_id))
            except FapreviewError:
                return []  # not kept: read again when the store can say
        return list(self._lineages[candidate_id])

    def lineage_text(self, candidate: CandidateItem | None,
                     steps: list[LineageStep] | None = None) -> str:
        """"revision 2 of sadness-0: by anna, 'eyes should close'"; "" for the rules' own
        (``steps``: its lineage, when already read)."""
        if candidate is None:
            return ""
        if steps is None:
            steps = self.lineage(candidate.id)
        if len(steps) < 2:
            return ""
        root = self.controller.candidate(steps[0].candidate_id)
        root_name = root.key if root is not None else f"candidate {steps[0].candidate_id}"
        last = steps[-1]
        text = f"revision {len(steps) - 1} of {root_name}: by {last.reviewer or 'unknown'}"
        if last.reason:
            text += f", '{last.reason}'"
        return text

    @staticmethod
    def lineage_detail(steps: list[LineageStep]) -> str:
        """Every step with its changes, for a tooltip."""
        lines = []
        for i, step in enumerate(steps):
            if step.parent_id is None:
                lines.append(f"{step.candidate_id}: the rules' candidate")
                continue
            lines.append(f"{step.candidate_id}: revision {i} by {step.reviewer or 'unknown'}"
                         f"{' at ' + step.time if step.time else ''}: {step.reason or ''}")
            lines.extend(f"    {change}" for change in step.changes)
        return "\n".join(lines)
