;; home -> depot -> town over a rough short cut or a smooth detour; a spare at the depot.
(define (problem flat-tire-3)
  (:domain flat-tire)
  (:objects home depot farm town - place)
  (:init (car-at home) (tyre-ok) (spare-at depot)
         (link home depot) (link depot town) (rough depot town)
         (link depot farm) (link farm town))
  (:goal (car-at town)))
