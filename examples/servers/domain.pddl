;; A single-agent PPDDL domain in the style of IPPC's sysadmin: restarting a machine brings
;; it up with probability 0.9 but may knock each linked machine down (a universal effect
;; with an independent probabilistic effect per machine). Every restart costs 1.
(define (domain servers)
  (:requirements :typing :negative-preconditions :conditional-effects :universal-preconditions
                 :probabilistic-effects :action-costs)
  (:types machine)
  (:predicates (up ?m - machine) (link ?m ?n - machine))
  (:functions (total-cost) - number)
  (:action restart
    :parameters (?m - machine)
    :precondition (not (up ?m))
    :effect (and (probabilistic 9/10 (up ?m))
                 (forall (?n - machine)
                   (when (and (link ?m ?n) (up ?n)) (probabilistic 1/4 (not (up ?n)))))
                 (increase (total-cost) 1))))
