#!/usr/bin/python3
"""Draws docs/images/architecture.png: the data flow of gesture_learning (regenerate after changing it)."""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch  # noqa: E402

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'docs', 'images', 'architecture.png')

BOXES = {  # name: (x, y, w, h, colour, text)
    'sim': (0.5, 7.2, 9.0, 1.3, '#dbe9f6', 'Simulator nodelet — Bullet world, 2 NAOs, IK primitives, LEDs, cameras'),
    'perc_l': (0.5, 5.0, 4.2, 1.4, '#e3f1dc', 'Perception (learner)\nhead/torso → MOG2 → limbs → feature graph\nsegments · feedback light'),
    'perc_d': (5.3, 5.0, 4.2, 1.4, '#e3f1dc', 'Perception (demonstrator)\nsees the learner\'s reaction'),
    'rec_l': (0.5, 2.9, 4.2, 1.3, '#fbe8d3', 'Recognition (learner)\naffinity matrix → detectors → classifier'),
    'rec_d': (5.3, 2.9, 4.2, 1.3, '#fbe8d3', 'Recognition (demonstrator)\nreaction classifier'),
    'learner': (0.5, 0.8, 4.2, 1.3, '#f3dcef', 'learner_node (rospy)\nconfidence table / bandit, persisted'),
    'demo': (5.3, 0.8, 4.2, 1.3, '#f3dcef', 'demonstrator_node (rospy)\nemotional state → gesture; LEDs'),
}
ARROWS = [('sim', 'perc_l', 'camera/image_raw\n(zero-copy)'), ('sim', 'perc_d', ''), ('perc_l', 'rec_l', 'features, segment'),
          ('perc_d', 'rec_d', ''), ('rec_l', 'learner', 'gesture'), ('rec_d', 'demo', 'reaction')]


def centre(name, side):
    x, y, w, h = BOXES[name][:4]
    return (x + w / 2, y) if side == 'bottom' else (x + w / 2, y + h)


def main():
    fig, ax = plt.subplots(figsize=(9, 7.6), dpi=100)
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 9)
    ax.axis('off')
    for name, (x, y, w, h, colour, text) in BOXES.items():
        ax.add_patch(FancyBboxPatch((x, y), w, h, boxstyle='round,pad=0.05', fc=colour, ec='#555555'))
        ax.text(x + w / 2, y + h / 2, text, ha='center', va='center', fontsize=9)
    for a, b, label in ARROWS:
        start, end = centre(a, 'bottom'), centre(b, 'top')
        ax.add_patch(FancyArrowPatch(start, end, arrowstyle='-|>', mutation_scale=14, color='#333333'))
        if label:
            ax.text((start[0] + end[0]) / 2 + 0.1, (start[1] + end[1]) / 2, label, fontsize=8, va='center')
    # the loop closes through the world: actions move the robots, LEDs light up in the simulator
    ax.annotate('', xy=(0.3, 7.8), xytext=(0.3, 1.4), arrowprops=dict(arrowstyle='-|>', color='#8a2be2', lw=1.5,
                                                                      connectionstyle='arc3,rad=-0.25'))
    ax.text(0.05, 4.6, 'ExecutePrimitive\n(reaction)', rotation=90, fontsize=8, color='#8a2be2', va='center')
    ax.annotate('', xy=(9.7, 7.8), xytext=(9.7, 1.4), arrowprops=dict(arrowstyle='-|>', color='#8a2be2', lw=1.5,
                                                                      connectionstyle='arc3,rad=0.25'))
    ax.text(9.8, 4.6, 'gesture + SetLeds\n(green / red)', rotation=90, fontsize=8, color='#8a2be2', va='center')
    ax.set_title('gesture_learning: one nodelet manager, two robots, learning from green and red lights', fontsize=10)
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    fig.savefig(OUT, bbox_inches='tight')
    print(f'wrote {os.path.normpath(OUT)}')


if __name__ == '__main__':
    main()
