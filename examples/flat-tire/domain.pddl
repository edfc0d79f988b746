;; A single-agent PPDDL domain in the style of IPPC's tireworld: no action has an :agent,
;; so the robot owns every action and the game is an MDP (players: robot).
;; Rough roads flatten the tyre more often (a conditional probabilistic effect); fitting
;; the spare may fail, and a failed attempt may also drop it (a nested probabilistic effect).
(define (domain flat-tire)
  (:requirements :typing :conditional-effects :negative-preconditions :probabilistic-effects)
  (:types place)
  (:predicates (car-at ?p - place) (link ?from ?to - place) (rough ?from ?to - place)
               (spare-at ?p - place) (carrying-spare) (tyre-ok))
  (:action drive
    :parameters (?from ?to - place)
    :precondition (and (car-at ?from) (link ?from ?to) (tyre-ok))
    :effect (and (not (car-at ?from)) (car-at ?to)
                 (when (rough ?from ?to) (probabilistic 1/2 (not (tyre-ok))))
                 (when (not (rough ?from ?to)) (probabilistic 1/5 (not (tyre-ok))))))
  (:action pick-up-spare
    :parameters (?p - place)
    :precondition (and (car-at ?p) (spare-at ?p) (not (carrying-spare)))
    :effect (and (carrying-spare) (not (spare-at ?p))))
  (:action fit-spare
    :precondition (and (carrying-spare) (not (tyre-ok)))
    :effect (probabilistic 0.8 (and (tyre-ok) (not (carrying-spare)))
                           0.2 (probabilistic 0.5 (not (carrying-spare))))))
