;; Three machines in a line a - b - c, all down: the least expected number of restarts
;; until all are up.
(define (problem servers-3)
  (:domain servers)
  (:objects a b c - machine)
  (:init (link a b) (link b a) (link b c) (link c b))
  (:goal (forall (?m - machine) (up ?m)))
  (:metric minimize (total-cost)))
