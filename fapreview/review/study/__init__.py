"""Recognition studies: a panel recognises the emotion of each face without being told it, then
rates its similarity to the intended word; the agreement is reported as a paper would.

``records`` (what the store hands out), ``protocol`` (choices, numbering, each reviewer's seeded
order, the checks of an answer), ``rows`` (the SQL), ``api`` (:class:`~.api.Studies`, what
``Store.studies`` gives), ``approval`` (approval policies that use a study), ``results`` (the
statistics), ``report`` and ``plots`` (the files of ``fapreview study report``; matplotlib is
imported only when a figure is drawn). Nothing is imported here, so that the store's listing can
use ``approval`` without loading the rest.
"""
